#!/usr/bin/env python3
"""rostest of arm_poses, rccar_command and rccar_movement on synthetic figures."""

import math
import os
import sys
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from body_synthetic import H, W, figure  # noqa: E402
from sk_tracking.layout import Layout  # noqa: E402
from sk_tracking.msg import Holistic  # noqa: E402
from sk_tracking.perception import Detection  # noqa: E402
from sk_tracking.ros.convert import to_holistic  # noqa: E402
from ros_helpers import Collector  # noqa: E402

LAYOUT = Layout(('pose',))
UP = Detection({'pose': figure(left_wrist=(500, 40), right_wrist=(140, 40))}, W, H, 0.0)


class ArmRccarTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pub = rospy.Publisher('H_Topic', Holistic, queue_size=10)
        cls.arm = Collector('arm/command', JointTrajectory)
        cls.commands = Collector('/cmd_command', String)
        cls.twists = Collector('cmd_vel', Twist)
        deadline = rospy.get_time() + 10
        while cls.pub.get_num_connections() < 2 and rospy.get_time() < deadline:
            rospy.sleep(0.1)
        rospy.sleep(0.5)

    def test_arms_up_drives_arm_then_reset_and_rccar_forward_left(self):
        self.arm.take()
        t_end = rospy.get_time() + 2.0  # hold_s is 1.0 in the .test file
        while rospy.get_time() < t_end:
            self.pub.publish(to_holistic(LAYOUT, UP, rospy.Time.now()))
            rospy.sleep(1 / 15.0)
        arm = self.arm.take()
        self.assertEqual(len(arm), 2, arm)
        self.assertEqual(arm[0].joint_names, ['joint%d' % i for i in range(1, 7)])
        self.assertAlmostEqual(arm[0].points[0].positions[3], math.radians(80))
        self.assertAlmostEqual(arm[1].points[0].positions[5], math.radians(-45))
        self.assertAlmostEqual(arm[1].points[0].positions[3], 0.0)
        self.assertTrue(self.commands.take()[-1].data == '1,1')
        twists = self.twists.take()
        self.assertTrue(any(abs(t.linear.x - 0.3) < 1e-6 and abs(t.angular.z - 0.8) < 1e-6 for t in twists))
        rospy.sleep(1.2)  # two empty windows
        self.assertEqual(self.twists.take()[-1].linear.x, 0.0)


if __name__ == '__main__':
    rospy.init_node('body_arm_rccar_test')
    rostest.rosrun('sk_tracking', 'body_arm_rccar', ArmRccarTest)
