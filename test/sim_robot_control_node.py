#!/usr/bin/env python3
"""rostest node: gestures -> robot control -> simulator: GO moves /odom forward, STOP halts it."""

import sys
import time
import unittest

import rospy
import rostest
from cmd_vel_probe import GestureSender
from nav_msgs.msg import Odometry


class SimRobotControl(unittest.TestCase):
    def x(self):
        return rospy.wait_for_message('odom', Odometry, timeout=10.0).pose.pose.position.x

    def test_go_gesture_drives_simulated_base_and_stop_halts_it(self):
        rospy.init_node('sim_robot_control_test')
        sender = GestureSender(rate_hz=15.0)
        self.assertTrue(sender.wait_for_subscriber())
        time.sleep(1.0)
        x0 = self.x()
        sender.start('GO', 'GO')
        time.sleep(2.5)
        x1 = self.x()
        rospy.loginfo('GO gestures for 2.5 s moved the base %.3f m', x1 - x0)
        self.assertGreater(x1 - x0, 0.12)
        sender.start('STOP', 'STOP')
        time.sleep(1.0)
        x2 = self.x()
        time.sleep(1.0)
        sender.stop()
        self.assertLess(abs(self.x() - x2), 0.01)


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'sim_robot_control', SimRobotControl, sys.argv)
