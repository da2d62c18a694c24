#!/usr/bin/env python3
"""rostest node: gestures drive robot control on both cmd_vel topics and stop it."""

import os
import sys
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cmd_vel_probe import STOP_BOUND_S, TOPICS, GestureSender, TwistProbe, is_zero  # noqa: E402
from ros_helpers import DEADLINE_S, RosoutLog, wait_for_connections  # noqa: E402

TIMEOUT_S = 0.5  # robot_control's timeout_s in robot_control_drive.test


class RobotControlDrive(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('robot_control_drive_test')
        cls.probe = TwistProbe()
        cls.log = RosoutLog()
        cls.sender = GestureSender(rate_hz=20.0)
        for endpoint in [cls.sender.pub] + cls.probe.subscribers:
            wait_for_connections(endpoint)
        cls.log.wait_connected('/robot_control')

    def setUp(self):
        self.probe.clear()

    def tearDown(self):
        # The next test starts from a stopped base.
        self.sender.stop()
        self.probe.wait_stopped()

    def test_go_gives_positive_linear_on_both_topics(self):
        self.sender.start('GO', 'GO')
        for topic in TOPICS:
            hit = self.probe.wait_for(lambda t: t.linear.x > 0, topic, DEADLINE_S)
            self.assertIsNotNone(hit, 'no Twist with linear.x > 0 on %s' % topic)
            self.assertEqual(hit[1].angular.z, 0.0)

    def test_left_gives_positive_angular_z(self):
        self.sender.start('turn_left_class', 'LEFT')
        for topic in TOPICS:
            hit = self.probe.wait_for(lambda t: t.angular.z > 0, topic, DEADLINE_S)
            self.assertIsNotNone(hit, 'no Twist with angular.z > 0 (REP 103 left) on %s' % topic)

    def test_right_gives_negative_angular_z(self):
        self.sender.start('RIGHT', 'RIGHT')
        hit = self.probe.wait_for(lambda t: t.angular.z < 0, 'cmd_vel', DEADLINE_S)
        self.assertIsNotNone(hit)

    def test_zero_within_timeout_when_gestures_stop(self):
        self.sender.start('GO', 'GO')
        self.assertIsNotNone(self.probe.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', DEADLINE_S))
        last_sent_s = self.sender.stop()
        for topic in TOPICS:
            hit = self.probe.wait_for(is_zero, topic, DEADLINE_S, after_s=last_sent_s)
            self.assertIsNotNone(hit, 'no zero Twist on %s after gestures stopped' % topic)
            latency_s = hit[0] - last_sent_s
            rospy.loginfo('zero on %s %.3f s after the last gesture', topic, latency_s)
            # Load only delays a stop, so the lower bound holds on any machine: a stop from
            # the watchdog, not earlier. The upper one is generous; make bench measures it.
            self.assertGreaterEqual(latency_s, TIMEOUT_S - 0.06)
            self.assertLessEqual(latency_s, TIMEOUT_S + STOP_BOUND_S)

    def test_nobody_gives_zero_at_once(self):
        # robot control logs a stop's reason only when it differs from the last stop's:
        # stop once with STOP first, so that the reason this test waits for is news.
        for name, check in (('GO', lambda t: t.linear.x > 0), ('STOP', is_zero), ('GO', lambda t: t.linear.x > 0)):
            start_s = time.monotonic()
            self.sender.start(name, name)
            self.assertIsNotNone(self.probe.wait_for(check, 'cmd_vel', DEADLINE_S, after_s=start_s), name)
        mark = self.log.mark('/robot_control')
        self.sender.start('', '')
        start_s = time.monotonic()
        hit = self.probe.wait_for(is_zero, 'cmd_vel', DEADLINE_S, after_s=start_s)
        self.assertIsNotNone(hit)
        # Empty gestures keep arriving, so the watchdog has no reason to act: the node
        # says why it stopped (was: within 0.4 s of wall time, which a busy machine missed).
        self.log.wait_for_line('/robot_control', 'stopped (nobody in view)', after=mark)
        self.assertLess(hit[0] - start_s, STOP_BOUND_S)

    def test_stop_gesture_gives_zero_and_then_silence(self):
        self.sender.start('GO', 'GO')
        self.assertIsNotNone(self.probe.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', DEADLINE_S))
        self.sender.start('STOP', 'STOP')
        start_s = time.monotonic()
        hit = self.probe.wait_for(is_zero, 'cmd_vel', DEADLINE_S, after_s=start_s)
        self.assertIsNotNone(hit)
        # STOP keeps arriving at 20 Hz; robot control publishes only changes, so cmd_vel
        # goes quiet (a node publishing every tick never has a quiet second).
        self.probe.wait_quiet('cmd_vel', quiet_s=1.0)


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'robot_control_drive', RobotControlDrive, sys.argv)
