#!/usr/bin/env python3
"""rostest node for viz_nodes.test: odom_path and static_frame as RViz sees them."""

import math
import os
import subprocess
import sys
import threading
import unittest

import rospkg
import rospy
import rostest
import tf2_ros
from nav_msgs.msg import Odometry, Path

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from ros_helpers import DEADLINE_S, wait_for, wait_for_connections  # noqa: E402

SCRIPTS = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts')


def odometry(t, x, y=0.0, yaw_rad=0.0):
    msg = Odometry()
    msg.header.stamp = rospy.Time.from_sec(t)
    msg.header.frame_id = 'odom'
    msg.child_frame_id = 'base_link'
    msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
    msg.pose.pose.orientation.z, msg.pose.pose.orientation.w = math.sin(yaw_rad / 2), math.cos(yaw_rad / 2)
    return msg


class Paths:
    """The newest Path on a topic (a new subscriber gets the latched one first)."""

    def __init__(self, topic='odom_path'):
        self.lock = threading.Lock()
        self.newest = None
        self.sub = rospy.Subscriber(topic, Path, self._on_path, queue_size=10)

    def _on_path(self, msg):
        with self.lock:
            self.newest = msg

    def xs(self):
        with self.lock:
            return None if self.newest is None else [round(p.pose.position.x, 3) for p in self.newest.poses]


class VizNodes(unittest.TestCase):
    def test_1_odom_path_follows_the_odometry_and_restarts_when_time_runs_back(self):
        pub = rospy.Publisher('odom', Odometry, queue_size=100)
        paths = Paths()
        wait_for_connections(pub)
        for i in range(65):  # 0 .. 1 m in 1/64 m steps (exact in binary), 6.4 s of odometry time
            pub.publish(odometry(100.0 + i * 0.1, i / 64.0))
        xs = wait_for(paths.xs, lambda xs: xs and xs[-1] == 1.0, what='a path ending at x = 1.0')
        self.assertEqual(xs, [round(0.125 * k, 3) for k in range(9)])  # a pose every min_step_m
        msg = paths.newest
        self.assertEqual(msg.header.frame_id, 'odom')
        self.assertEqual(msg.poses[-1].header.stamp, rospy.Time.from_sec(106.4))
        self.assertTrue(all(p.header.frame_id == 'odom' for p in msg.poses))

        late = Paths()  # latched: a viewer started later still gets the path
        wait_for(late.xs, lambda xs: xs and xs[-1] == 1.0, what='the latched path on a late subscriber')

        pub.publish(odometry(5.0, 3.0))  # a replay started again
        wait_for(paths.xs, lambda xs: xs == [3.0], what='a new path of one pose after time ran back')

        for i in range(1, 200):  # max_poses: 50, the oldest go first
            pub.publish(odometry(5.0 + i * 0.1, 3.0 + i * 0.1))
        xs = wait_for(paths.xs, lambda xs: xs and xs[-1] == round(3.0 + 199 * 0.1, 3), what='the path at x = 22.9')
        self.assertEqual(len(xs), 50)

    def test_2_static_frame_puts_the_camera_in_odom(self):
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        t = wait_for(lambda: buffer.lookup_transform('odom', 'test_camera', rospy.Time(0))
                     if buffer.can_transform('odom', 'test_camera', rospy.Time(0)) else None,
                     what='odom -> test_camera on /tf_static')
        tr, q = t.transform.translation, t.transform.rotation
        self.assertEqual((tr.x, tr.y, tr.z), (0.5, -1.0, 1.25))
        # roll -90 then yaw -90: the optical axes look along odom's +x
        for got, want in zip((q.x, q.y, q.z, q.w), (-0.5, 0.5, -0.5, 0.5)):
            self.assertAlmostEqual(got, want)

    def test_3_bad_parameters_exit_2_naming_them(self):
        bad = [('odom_path.py', 'min_step_m', '0'), ('odom_path.py', 'max_poses', '1'),
               ('odom_path.py', 'publish_rate_hz', 'fast'), ('static_frame.py', 'x', 'left'),
               ('static_frame.py', 'child_frame', '/camera'), ('static_frame.py', 'yaw_deg', '400')]
        for i, (script, name, value) in enumerate(bad):
            with self.subTest(script=script, parameter=name):
                proc = subprocess.run([sys.executable, os.path.join(SCRIPTS, script), '__name:=bad_viz_%d' % i,
                                       '_%s:=%s' % (name, value)], capture_output=True, text=True,
                                      timeout=DEADLINE_S)
                self.assertEqual(proc.returncode, 2, proc.stderr)
                self.assertIn('parameter %s' % name, proc.stderr)


if __name__ == '__main__':
    rospy.init_node('viz_nodes_test')
    rostest.rosrun('sk_tracking', 'viz_nodes', VizNodes, sys.argv)
