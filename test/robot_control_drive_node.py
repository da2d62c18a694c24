#!/usr/bin/env python3
"""rostest node: gestures drive robot control on both cmd_vel topics and stop it."""

import sys
import time
import unittest

import rospy
import rostest

from cmd_vel_probe import TOPICS, GestureSender, TwistProbe, is_zero

TIMEOUT_S = 0.5  # robot_control's timeout_s in robot_control_drive.test


class RobotControlDrive(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('robot_control_drive_test')
        cls.probe = TwistProbe()
        cls.sender = GestureSender(rate_hz=20.0)
        assert cls.sender.wait_for_subscriber(), 'robot_control never subscribed to gesture'
        time.sleep(0.5)  # let the cmd_vel subscriptions connect too

    def setUp(self):
        self.probe.clear()

    def tearDown(self):
        # Wait out every timeout so the next test starts from a stopped base.
        self.sender.stop()
        time.sleep(TIMEOUT_S + 0.5)

    def test_go_gives_positive_linear_on_both_topics(self):
        self.sender.start('GO', 'GO')
        for topic in TOPICS:
            hit = self.probe.wait_for(lambda t: t.linear.x > 0, topic, 3.0)
            self.assertIsNotNone(hit, 'no Twist with linear.x > 0 on %s' % topic)
            self.assertEqual(hit[1].angular.z, 0.0)

    def test_left_gives_positive_angular_z(self):
        self.sender.start('turn_left_class', 'LEFT')
        for topic in TOPICS:
            hit = self.probe.wait_for(lambda t: t.angular.z > 0, topic, 3.0)
            self.assertIsNotNone(hit, 'no Twist with angular.z > 0 (REP 103 left) on %s' % topic)

    def test_right_gives_negative_angular_z(self):
        self.sender.start('RIGHT', 'RIGHT')
        hit = self.probe.wait_for(lambda t: t.angular.z < 0, 'cmd_vel', 3.0)
        self.assertIsNotNone(hit)

    def test_zero_within_timeout_when_gestures_stop(self):
        self.sender.start('GO', 'GO')
        self.assertIsNotNone(self.probe.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', 3.0))
        last_sent_s = self.sender.stop()
        for topic in TOPICS:
            hit = self.probe.wait_for(is_zero, topic, TIMEOUT_S + 1.0, after_s=last_sent_s)
            self.assertIsNotNone(hit, 'no zero Twist on %s after gestures stopped' % topic)
            latency_s = hit[0] - last_sent_s
            rospy.loginfo('zero on %s %.3f s after the last gesture', topic, latency_s)
            self.assertLessEqual(latency_s, TIMEOUT_S + 0.1)
            self.assertGreaterEqual(latency_s, TIMEOUT_S - 0.06)  # a stop from the watchdog, not earlier

    def test_nobody_gives_zero_at_once(self):
        self.sender.start('GO', 'GO')
        self.assertIsNotNone(self.probe.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', 3.0))
        self.sender.start('', '')
        start_s = time.monotonic()
        hit = self.probe.wait_for(is_zero, 'cmd_vel', 1.0, after_s=start_s)
        self.assertIsNotNone(hit)
        self.assertLess(hit[0] - start_s, TIMEOUT_S - 0.1, 'nobody must stop before the timeout')

    def test_stop_gesture_gives_zero_and_then_silence(self):
        self.sender.start('GO', 'GO')
        self.assertIsNotNone(self.probe.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', 3.0))
        self.sender.start('STOP', 'STOP')
        start_s = time.monotonic()
        hit = self.probe.wait_for(is_zero, 'cmd_vel', 1.0, after_s=start_s)
        self.assertIsNotNone(hit)
        time.sleep(0.5)
        later = [m for t, m in self.probe.messages('cmd_vel') if t > hit[0] + 0.3]
        self.assertEqual(later, [], 'robot control keeps publishing while stopped')


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'robot_control_drive', RobotControlDrive, sys.argv)
