#!/usr/bin/env python3
"""One fixed transform on /tf_static: ``parent_frame -> child_frame`` (default
``odom -> camera``), placed by ``x``, ``y``, ``z`` (m) and ``roll_deg``, ``pitch_deg``,
``yaw_deg`` (about the parent's fixed axes, roll first), as tf's
static_transform_publisher would (Debian packages its library, not that executable).
The demo's viewer uses it to stand the camera, whose frame the skeleton is drawn in, in
the robot's world (sk_tracking.viz.frames).
"""

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped

from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.viz.frames import frame_quaternion, static_frame_config


def transform_of(config):
    t = TransformStamped()
    t.header.stamp = rospy.Time.now()
    t.header.frame_id = config.parent_frame
    t.child_frame_id = config.child_frame
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = config.x, config.y, config.z
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = frame_quaternion(config)
    return t


def main():
    init_node('static_frame')
    config = build_or_exit(lambda: static_frame_config(private_lookup))
    broadcaster = tf2_ros.StaticTransformBroadcaster()  # latched: late listeners get it too
    broadcaster.sendTransform(transform_of(config))
    rospy.spin()


if __name__ == '__main__':
    main()
