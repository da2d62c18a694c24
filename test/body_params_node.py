#!/usr/bin/env python3
"""Bad parameters end posture_control and fall_detector with exit code 2, naming the parameter."""

import subprocess
import unittest

import rospy
import rostest


class BodyParamsTest(unittest.TestCase):
    def run_node(self, script, param, value):
        name = 'bad_' + script.split('.')[0]
        rospy.set_param('/%s/%s' % (name, param), value)
        proc = subprocess.run(['rosrun', 'sk_tracking', script, '__name:=' + name], capture_output=True,
                              text=True, timeout=30)
        return proc.returncode, proc.stdout + proc.stderr

    def test_posture_bad_hold_frames(self):
        code, out = self.run_node('posture_control.py', 'hold_frames', 0.5)
        self.assertEqual(code, 2, out)
        self.assertIn('hold_frames', out)

    def test_fall_bad_margin(self):
        code, out = self.run_node('fall_detector.py', 'margin_px', 'high')
        self.assertEqual(code, 2, out)
        self.assertIn('margin_px', out)


if __name__ == '__main__':
    rospy.init_node('body_params_test')
    rostest.rosrun('sk_tracking', 'body_params', BodyParamsTest)
