#!/usr/bin/env python3
"""rostest node: a bad robot control parameter ends the node with exit code 2, naming it."""

import os
import subprocess
import sys
import unittest

import rospkg
import rospy
import rostest

SCRIPT = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts', 'robot_control.py')

BAD = [('timeout_s', '-1'), ('cmd_vel_topics', '[]'), ('linear_speed_mps', '2.0'),
       ('rate_hz', 'fast'), ('max_linear_accel_mps2', '0')]


class RobotControlParams(unittest.TestCase):
    def test_bad_parameters_exit_2_naming_them(self):
        for i, (name, value) in enumerate(BAD):
            with self.subTest(parameter=name):
                proc = subprocess.run(
                    [sys.executable, SCRIPT, '__name:=bad_robot_control_%d' % i, '_%s:=%s' % (name, value)],
                    capture_output=True, text=True, timeout=30)
                self.assertEqual(proc.returncode, 2, proc.stderr)
                self.assertIn('parameter %s' % name, proc.stderr)


if __name__ == '__main__':
    rospy.init_node('robot_control_params_test')
    rostest.rosrun('sk_tracking', 'robot_control_params', RobotControlParams, sys.argv)
