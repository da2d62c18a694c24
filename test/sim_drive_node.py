#!/usr/bin/env python3
"""rostest node: the simulator node moves /odom with cmd_vel, stops on silence, moves the arm."""

import math
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class SimDrive(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('sim_drive_test')
        cls.lock = threading.Lock()
        cls.odom = None
        cls.joints = None
        rospy.Subscriber('odom', Odometry, cls._on_odom, queue_size=1)
        rospy.Subscriber('joint_states', JointState, cls._on_joints, queue_size=1)
        cls.cmd_pub = rospy.Publisher('cmd_vel', Twist, queue_size=1)
        cls.arm_pub = rospy.Publisher('arm/command', JointTrajectory, queue_size=1)
        deadline = time.monotonic() + 20.0
        while (cls.odom is None or cls.joints is None or cls.cmd_pub.get_num_connections() == 0
               or cls.arm_pub.get_num_connections() == 0) and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.5)  # the base settles on the ground

    @classmethod
    def _on_odom(cls, msg):
        with cls.lock:
            cls.odom = msg

    @classmethod
    def _on_joints(cls, msg):
        with cls.lock:
            cls.joints = msg

    def pose(self):
        with self.lock:
            p = self.odom.pose.pose
            return p.position.x, p.position.y, yaw_of(p.orientation), self.odom.twist.twist.linear.x

    def drive(self, linear, angular, seconds):
        twist = Twist()
        twist.linear.x, twist.angular.z = linear, angular
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.cmd_pub.publish(twist)
            time.sleep(0.05)

    def test_1_go_for_2_s_moves_odom_forward(self):
        x0, y0, yaw0, _ = self.pose()
        self.drive(0.1, 0.0, 2.0)
        x, y, yaw, _ = self.pose()
        rospy.loginfo('GO 2 s: dx %.3f dy %.3f dyaw %.3f', x - x0, y - y0, yaw - yaw0)
        self.assertGreater(x - x0, 0.12)
        self.assertLess(abs(y - y0), 0.03)

    def test_2_base_stops_when_cmd_vel_goes_silent(self):
        self.drive(0.3, 0.0, 1.0)
        time.sleep(1.5)  # cmd_timeout_s 0.5 plus braking
        x0 = self.pose()[0]
        time.sleep(1.0)
        self.assertLess(abs(self.pose()[0] - x0), 0.01)
        self.assertLess(abs(self.pose()[3]), 0.02)

    def test_3_left_turns_counter_clockwise(self):
        yaw0 = self.pose()[2]
        self.drive(0.0, 0.5, 2.0)
        turned = math.atan2(math.sin(self.pose()[2] - yaw0), math.cos(self.pose()[2] - yaw0))
        rospy.loginfo('LEFT 0.5 rad/s 2 s: turned %.3f rad', turned)
        self.assertGreater(turned, 0.5)

    def test_4_arm_reaches_target(self):
        target = {'joint1': 0.6, 'joint2': -0.3, 'joint5': 0.4}
        msg = JointTrajectory(joint_names=list(target))
        msg.points = [JointTrajectoryPoint(positions=list(target.values()), time_from_start=rospy.Duration(1.0))]
        self.arm_pub.publish(msg)
        time.sleep(3.0)
        with self.lock:
            state = dict(zip(self.joints.name, self.joints.position))
        for name, value in target.items():
            self.assertAlmostEqual(state[name], value, delta=0.03, msg=name)
        self.assertAlmostEqual(state['joint4'], 0.0, delta=0.03)

    def test_5_bad_arm_command_is_dropped(self):
        with self.lock:
            before = dict(zip(self.joints.name, self.joints.position))
        msg = JointTrajectory(joint_names=['joint1', 'gripper'])
        msg.points = [JointTrajectoryPoint(positions=[-1.0, 0.0], time_from_start=rospy.Duration(0.5))]
        self.arm_pub.publish(msg)
        time.sleep(1.5)
        with self.lock:
            after = dict(zip(self.joints.name, self.joints.position))
        self.assertAlmostEqual(after['joint1'], before['joint1'], delta=0.02)


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'sim_drive', SimDrive, sys.argv)
