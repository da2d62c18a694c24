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
from ros_helpers import Collector, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.msg import Holistic  # noqa: E402
from sk_tracking.perception.landmark_detector import Detection  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402
from sk_tracking.ros.convert import to_holistic  # noqa: E402

LAYOUT = Layout(('pose',))
UP = Detection({'pose': figure(left_wrist=(500, 40), right_wrist=(140, 40))}, W, H, 0.0)


class ArmRccarTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pub = rospy.Publisher('H_Topic', Holistic, queue_size=10)
        cls.arm = Collector('arm/command', JointTrajectory)
        cls.commands = Collector('/cmd_command', String)
        cls.twists = Collector('rccar/cmd_vel', Twist)
        wait_for_connections(cls.pub, 2)  # arm_poses and rccar_command
        for collector in (cls.arm, cls.commands, cls.twists):
            wait_for_connections(collector.sub)

    def test_arms_up_drives_arm_then_reset_and_rccar_forward_left(self):
        self.arm.take()
        # Arms up until the arm has had its pose and, hold_s (1.0) later, its reset; held
        # on, the pose does not fire again (the commander re-arms only when it ends).
        def arm_commands():
            self.pub.publish(to_holistic(LAYOUT, UP, rospy.Time.now()))
            return self.arm.messages()
        arm = wait_for(arm_commands, lambda got: len(got) >= 2, what='the arm pose then its reset', period_s=1 / 15.0)

        def twists():
            self.pub.publish(to_holistic(LAYOUT, UP, rospy.Time.now()))
            return self.twists.messages()
        wait_for(twists, lambda ts: any(abs(t.linear.x - 0.3) < 1e-6 and abs(t.angular.z - 0.8) < 1e-6 for t in ts),
                 what='a forward-left Twist (0.3, 0.8) on cmd_vel', period_s=1 / 15.0)
        self.assertEqual(self.arm.take(), arm, 'the held pose fired again')
        self.assertEqual(arm[0].joint_names, ['joint%d' % i for i in range(1, 7)])
        self.assertAlmostEqual(arm[0].points[0].positions[3], math.radians(80))
        self.assertAlmostEqual(arm[1].points[0].positions[5], math.radians(-45))
        self.assertAlmostEqual(arm[1].points[0].positions[3], 0.0)
        # No joint faster than max_joint_speed_radps (0.5): 80 deg takes 2.79 s, not move_s 1.5.
        for command in arm:
            self.assertAlmostEqual(command.points[0].time_from_start.to_sec(), math.radians(80) / 0.5, places=3)
        self.assertTrue(self.commands.take()[-1].data == '1,1')
        self.twists.take()
        # No landmarks: the next averaging window is empty and sends zero.
        self.twists.wait_for(lambda ts: ts and ts[-1].linear.x == 0.0 and ts[-1].angular.z == 0.0,
                             'a zero Twist after the frames stop')


if __name__ == '__main__':
    rospy.init_node('body_arm_rccar_test')
    rostest.rosrun('sk_tracking', 'body_arm_rccar', ArmRccarTest)
