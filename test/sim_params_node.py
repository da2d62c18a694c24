#!/usr/bin/env python3
"""rostest node: a bad simulator parameter ends the node with exit code 2, naming it."""

import os
import subprocess
import sys
import unittest

import rospkg
import rospy
import rostest

SCRIPT = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts', 'simulator.py')

BAD = [('rate_hz', '0'), ('real_time_factor', '-2'), ('publish_clock', 'perhaps'), ('cmd_timeout_s', 'x'),
       # issue #17: a safety timeout no config can switch off
       ('cmd_timeout_s', '.inf'), ('cmd_timeout_s', '.nan'), ('cmd_timeout_s', '6'),
       ('follow_clock', 'perhaps'), ('stamped_cmd_topic', '/robot_control/acted'),
       ('publish_tf', 'perhaps'), ('odom_frame', '/odom'),
       # issue #26: a tick of 1e-300 s steps never ended (no traceback, no exit: a hang)
       ('time_step_s', '1e-300')]


class SimParams(unittest.TestCase):
    def test_bad_parameters_exit_2_naming_them(self):
        for i, (name, value) in enumerate(BAD):
            with self.subTest(parameter=name):
                proc = subprocess.run([sys.executable, SCRIPT, '__name:=bad_simulator_%d' % i,
                                       '_%s:=%s' % (name, value)], capture_output=True, text=True, timeout=30)
                self.assertEqual(proc.returncode, 2, proc.stderr)
                self.assertIn('parameter %s' % name, proc.stderr)


if __name__ == '__main__':
    rospy.init_node('sim_params_test')
    rostest.rosrun('sk_tracking', 'sim_params', SimParams, sys.argv)
