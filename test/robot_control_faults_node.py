#!/usr/bin/env python3
"""rostest node: a killed gesture source, and a killed robot control, both give a zero Twist."""

import os
import signal
import subprocess
import sys
import time
import unittest

import rosnode
import rospkg
import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cmd_vel_probe import STOP_BOUND_S, TOPICS, GestureSender, TwistProbe, is_zero  # noqa: E402
from ros_helpers import DEADLINE_S, wait_for_connections  # noqa: E402

TIMEOUT_S = 0.5  # robot_control's timeout_s in robot_control_faults.test


def moving(twist):
    return twist.linear.x > 0


class RobotControlFaults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('robot_control_faults_test')
        cls.probe = TwistProbe()

    def test_1_killing_gesture_source_gives_zero(self):
        for topic in TOPICS:
            self.assertIsNotNone(self.probe.wait_for(moving, topic, DEADLINE_S),
                                 'gesture_source never made robot control move on %s' % topic)
        killed_s = time.monotonic()
        _, failed = rosnode.kill_nodes(['gesture_source'])
        self.assertEqual(failed, [])
        for topic in TOPICS:
            hit = self.probe.wait_for(is_zero, topic, DEADLINE_S, after_s=killed_s)
            self.assertIsNotNone(hit, 'no zero on %s after the gesture source died' % topic)
            rospy.loginfo('zero on %s %.3f s after killing the source', topic, hit[0] - killed_s)
            self.assertLessEqual(hit[0] - killed_s, TIMEOUT_S + STOP_BOUND_S)  # generous: a stop, not a speed

    def test_2_shutting_robot_control_down_gives_zero(self):
        self.probe.wait_stopped()  # test 1's stop
        sender = GestureSender(rate_hz=20.0)
        wait_for_connections(sender.pub)
        # Fresh gestures keep flowing, so the watchdog cannot be what stops it.
        sender.start('GO', 'GO')
        try:
            start_s = time.monotonic()
            for topic in TOPICS:
                self.assertIsNotNone(self.probe.wait_for(moving, topic, DEADLINE_S, after_s=start_s))
            killed_s = time.monotonic()
            _, failed = rosnode.kill_nodes(['robot_control'])
            self.assertEqual(failed, [])
            for topic in TOPICS:
                hit = self.probe.wait_for(is_zero, topic, DEADLINE_S, after_s=killed_s)
                self.assertIsNotNone(hit, 'no zero on %s when robot control shut down' % topic)
                rospy.loginfo('zero on %s %.3f s after the shutdown request', topic, hit[0] - killed_s)
                # Gestures keep flowing, so the watchdog has no cause: the zero is the
                # shutdown's (the bound is generous; make bench measures the figure).
                self.assertTrue(sender.running.is_set())
                self.assertLess(hit[0] - killed_s, STOP_BOUND_S)
        finally:
            sender.stop()

    def test_3_ctrl_c_gives_zero(self):
        """SIGINT, as Ctrl-C and roslaunch send it, gets the last zero out before the node exits."""
        script = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts', 'robot_control.py')
        proc = subprocess.Popen([sys.executable, script, '__name:=robot_control_sigint'])
        sender = GestureSender(rate_hz=20.0)
        try:
            wait_for_connections(sender.pub)
            sender.start('GO', 'GO')
            start_s = time.monotonic()
            for topic in TOPICS:
                self.assertIsNotNone(self.probe.wait_for(moving, topic, DEADLINE_S, after_s=start_s))
            killed_s = time.monotonic()
            proc.send_signal(signal.SIGINT)
            for topic in TOPICS:
                hit = self.probe.wait_for(is_zero, topic, DEADLINE_S, after_s=killed_s)
                self.assertIsNotNone(hit, 'no zero on %s after SIGINT' % topic)
                self.assertLess(hit[0] - killed_s, STOP_BOUND_S)  # gestures still flow: the shutdown's zero
            self.assertEqual(proc.wait(timeout=10), 0)
        finally:
            sender.stop()
            if proc.poll() is None:
                proc.kill()


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'robot_control_faults', RobotControlFaults, sys.argv)
