#!/usr/bin/env python3
"""Bad parameters end posture_control, fall_detector, fingertip_trajectory and rccar_command with
exit code 2, naming the parameter."""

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

    def assert_one_fatal_line(self, out, text):
        fatal = [line for line in out.splitlines() if 'bad parameter' in line]
        self.assertEqual(len(fatal), 1, out)
        self.assertIn(text, fatal[0])
        self.assertNotIn('Traceback', out)

    def test_fingertip_negative_start_frames(self):
        # The declaration's bound (rules/fingertip_config.py), before the library sees it.
        code, out = self.run_node('fingertip_trajectory.py', 'start_frames', -1)
        self.assertEqual(code, 2, out)
        self.assert_one_fatal_line(out, 'parameter start_frames must be a whole number >= 0')

    def test_rccar_command_infinite_threshold(self):
        code, out = self.run_node('rccar_command.py', 'out_threshold', float('inf'))
        self.assertEqual(code, 2, out)
        self.assert_one_fatal_line(out, 'parameter out_threshold must be a finite number, got inf')


if __name__ == '__main__':
    rospy.init_node('body_params_test')
    rostest.rosrun('sk_tracking', 'body_params', BodyParamsTest)
