#!/usr/bin/env python3
"""rostest node: the simulator's odom -> base_link on /tf follows its odometry, joint_states
carry the Husky's wheels, robot_state_publisher hangs the wheels, the arm and the pan-tilt's
links on the tree, and every robot_description is set."""

import math
import sys
import threading
import unittest
import xml.etree.ElementTree as ET

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

from ros_helpers import Collector, wait_for, wait_for_connections

WHEELS = ('front_left_wheel', 'rear_left_wheel', 'front_right_wheel', 'rear_right_wheel')
ARM = ('joint1', 'joint2', 'joint3', 'joint4', 'joint5', 'joint6')


def yaw_of(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class SimTf(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('sim_tf_test')
        cls.buffer = tf2_ros.Buffer(rospy.Duration(30.0))
        cls.listener = tf2_ros.TransformListener(cls.buffer)
        cls.odom = Collector('odom', Odometry)
        cls.joints = Collector('joint_states', JointState)
        cls.cmd_pub = rospy.Publisher('cmd_vel', Twist, queue_size=1)
        cls.head_joints_pub = rospy.Publisher('head/pan_tilt/joint_states', JointState, queue_size=1)
        wait_for_connections(cls.cmd_pub)
        cls.lock = threading.Lock()
        cls.speed_mps = 0.0
        cls.timer = rospy.Timer(rospy.Duration(0.05), cls._send)  # as robot control does, 20 Hz

    @classmethod
    def _send(cls, _):
        with cls.lock:
            speed = cls.speed_mps
        if speed:
            twist = Twist()
            twist.linear.x = speed
            cls.cmd_pub.publish(twist)

    def drive(self, speed_mps):
        with self.lock:
            type(self).speed_mps = speed_mps  # the class's, which the timer reads

    def lookup(self, parent, child, stamp=rospy.Time(0)):
        """The transform, once the tree links the two frames (waits, then fails naming them)."""
        def observe():
            try:
                return self.buffer.lookup_transform(parent, child, stamp)
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException):
                return None
        return wait_for(observe, what='a transform %s -> %s' % (parent, child)).transform

    def test_robot_descriptions_are_set(self):
        for param, root in (('/husky/robot_description', 'base_link'), ('/xarm/robot_description', 'link_base'),
                            ('/head/pan_tilt/robot_description', 'pan_tilt_base')):
            self.assertTrue(rospy.has_param(param), param)
            robot = ET.fromstring(rospy.get_param(param))
            children = {j.find('child').get('link') for j in robot.findall('joint')}
            self.assertEqual([l.get('name') for l in robot.findall('link') if l.get('name') not in children], [root])

    def test_pan_tilt_sim_publishes_the_joints_of_the_pan_tilt_urdf(self):
        robot = ET.fromstring(rospy.get_param('/head/pan_tilt/robot_description'))
        movable = sorted(j.get('name') for j in robot.findall('joint') if j.get('type') != 'fixed')
        msg = rospy.wait_for_message('head_sim/joint_states', JointState, timeout=30.0)
        self.assertEqual(sorted(msg.name), movable)

    def test_tf_follows_odom_while_driving(self):
        self.lookup('odom', 'base_link')
        self.odom.take()
        start_x = self.odom.wait_for(bool, 'odometry')[-1].pose.pose.position.x
        self.drive(0.3)
        try:
            msgs = self.odom.wait_for(lambda m: m[-1].pose.pose.position.x > start_x + 0.3, 'the base 0.3 m ahead')
        finally:
            self.drive(0.0)
        odom = msgs[-1]
        self.assertEqual((odom.header.frame_id, odom.child_frame_id), ('odom', 'base_link'))
        # The transform at the odometry's stamp is the odometry's pose: one source, one stamp.
        t = self.lookup('odom', 'base_link', odom.header.stamp)
        p, q = odom.pose.pose.position, odom.pose.pose.orientation
        self.assertAlmostEqual(t.translation.x, p.x, places=6)
        self.assertAlmostEqual(t.translation.y, p.y, places=6)
        self.assertAlmostEqual(t.translation.z, p.z, places=6)
        self.assertAlmostEqual(yaw_of(t.rotation), yaw_of(q), places=6)
        self.assertGreater(t.translation.z, 0.1)  # base_link rides above the ground
        self.assertAlmostEqual(odom.twist.twist.linear.x, 0.3, delta=0.1)
        for covariance in (odom.pose.covariance, odom.twist.covariance):
            diagonal = [covariance[7 * i] for i in range(6)]
            self.assertTrue(all(0 < v < 1e-4 for v in diagonal), diagonal)

    def test_joint_states_carry_the_wheels_turning_and_the_arm(self):
        first = self.joints.wait_for(bool, 'joint states')[-1]
        self.assertEqual(tuple(first.name), WHEELS + ARM)
        self.drive(0.3)
        try:
            def rolled(msgs):
                return msgs and all(p - p0 > 2.0 for p, p0 in zip(msgs[-1].position[:4], first.position[:4]))
            last = self.joints.wait_for(rolled, 'all four wheels turned 2 rad forward')[-1]
        finally:
            self.drive(0.0)
        self.assertTrue(all(v > 0.5 for v in last.velocity[:4]), last.velocity)

    def test_robot_state_publisher_hangs_the_wheels_arm_and_pan_tilt_on_the_tree(self):
        wheel = self.lookup('base_link', 'front_left_wheel_link')
        self.assertAlmostEqual(wheel.translation.x, 0.256, places=4)  # husky.urdf's joint origin
        self.assertAlmostEqual(wheel.translation.y, 0.2854, places=4)
        self.lookup('odom', 'rear_right_wheel_link')
        self.lookup('odom', 'base_footprint')
        self.lookup('base_link', 'imu_link')  # fixed joints, on /tf_static
        arm = self.lookup('odom', 'link_base')
        self.assertAlmostEqual(arm.translation.x, -2.0, places=3)  # the simulator's arm placement
        self.assertAlmostEqual(arm.translation.y, 2.0, places=3)
        self.lookup('odom', 'link6')
        self.lookup('pan_tilt_base', 'pan_tilt_camera_optical_frame')

    def test_wheel_links_turn_with_the_joint_states(self):
        def pitch_of(q):
            return math.atan2(2 * (q.w * q.y - q.z * q.x), 1 - 2 * (q.y * q.y + q.x * q.x))
        start = pitch_of(self.lookup('base_link', 'front_left_wheel_link').rotation)
        self.drive(0.3)
        try:
            wait_for(lambda: abs(pitch_of(self.lookup('base_link', 'front_left_wheel_link').rotation) - start),
                     lambda turned: turned > 0.5, what='the front left wheel link to turn in TF')
        finally:
            self.drive(0.0)

    def test_pan_tilt_links_follow_its_joint_states(self):
        """pan_tilt_sim's joint names; pan left and tilt up positive (hand_follower's convention)."""
        wait_for_connections(self.head_joints_pub)
        state = JointState(name=['pan_joint', 'tilt_joint'], position=[0.5, 0.3])

        def head():
            state.header.stamp = rospy.Time.now()
            self.head_joints_pub.publish(state)
            pan = yaw_of(self.lookup('pan_tilt_base', 'pan_tilt_pan_link').rotation)
            camera = self.lookup('pan_tilt_pan_link', 'pan_tilt_camera_link')  # x along the view
            q = camera.rotation
            view_z = 2 * (q.x * q.z - q.w * q.y)  # z of the camera's x axis in pan_tilt_pan_link
            return round(pan, 3), round(view_z, 3)
        wait_for(head, lambda got: got == (0.5, round(math.sin(0.3), 3)),
                 what='pan_tilt_pan_link turned 0.5 rad left and the camera looking 0.3 rad up in TF')


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'sim_tf', SimTf, sys.argv)
