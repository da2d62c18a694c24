#!/usr/bin/env python3
"""The base's path for viewers: ``odom`` (nav_msgs/Odometry) in, ``odom_path``
(nav_msgs/Path, latched, in the odometry's frame) out.

Nothing else publishes a path: the simulator publishes odometry only, and the demo
monitor plots its path after the run. A pose is kept when the base has moved
``min_step_m`` or turned ``min_turn_deg``; the path always ends at the newest pose, holds
at most ``max_poses`` (the oldest go first) and goes out at most ``publish_rate_hz`` times
a second of the odometry's time, only when it changed. Odometry running backwards in
time starts a new path (sk_tracking.viz.trail).
"""

import threading

import rospy
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry, Path

from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.viz.trail import PathTrail, trail_config


class OdomPathNode:
    def __init__(self, config):
        self.trail = PathTrail(config)
        self.lock = threading.Lock()
        self.pub = rospy.Publisher('odom_path', Path, queue_size=1, latch=True)
        rospy.Subscriber('odom', Odometry, self.on_odom, queue_size=50)

    def on_odom(self, msg):
        p = msg.pose.pose
        pose = (p.position.x, p.position.y, p.position.z,
                p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w)
        with self.lock:
            try:
                due = self.trail.update(msg.header.stamp.to_sec(), msg.header.frame_id, pose)
            except ValueError as exc:
                rospy.logwarn_throttle(5.0, 'dropping odom: %s' % exc)
                return
            path = self.to_path(msg.header) if due else None
        if path is not None:
            self.pub.publish(path)

    def to_path(self, header):
        path = Path()
        path.header.stamp = header.stamp
        path.header.frame_id = self.trail.frame_id
        for pose in self.trail.poses():
            stamped = PoseStamped()
            stamped.header.stamp = rospy.Time.from_sec(pose.t)
            stamped.header.frame_id = self.trail.frame_id
            stamped.pose.position.x, stamped.pose.position.y, stamped.pose.position.z = pose.x, pose.y, pose.z
            o = stamped.pose.orientation
            o.x, o.y, o.z, o.w = pose.qx, pose.qy, pose.qz, pose.qw
            path.poses.append(stamped)
        return path


def main():
    init_node('odom_path')
    build_or_exit(lambda: OdomPathNode(trail_config(private_lookup)))
    rospy.spin()


if __name__ == '__main__':
    main()
