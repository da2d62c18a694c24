#!/usr/bin/env python3
"""Follows the hand with a pan-tilt: hand centre from ``H_Topic`` -> PID -> joint targets.

Publishes ``hand_centre`` (geometry_msgs/PointStamped, pixels; nothing when no hand),
``hand_centre/camera_info`` (sensor_msgs/CameraInfo: the image size and an ideal pinhole K
and P from it and ``horizontal_fov_deg``, default 60; not a calibration, no distortion)
and ``pan_tilt/command`` (sensor_msgs/JointState: joints ``pan_joint``/``tilt_joint``
names as parameters, positions in rad) at ``rate_hz``. The targets go through the safety
layer (sk_tracking.control.guards.TargetGuard, ticked on the wall clock): inside the joint
limits (within a pan-tilt's hard maximum), never faster than ``max_speed_rps`` (within
its hard maximum), and held still when the hand is lost, when no message arrives for
``timeout_s`` (ROS time) or ``sync_timeout_s`` (wall time), when /clock goes back, and on
shutdown. The six PID gains (``pan_kp`` ... ``tilt_kd``) can be changed while it runs
(dynamic_reconfigure in ``~``).
"""

import threading

import rospy
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import CameraInfo, JointState

from sk_tracking.control.guards import TargetGuard
from sk_tracking.control.hand_follower_config import follower_config, gain_tunables
from sk_tracking.control.pan_tilt import hand_centre_px
from sk_tracking.msg import Holistic
from sk_tracking.perception.image_geometry import pinhole_matrices
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.guard import GuardLoop, input_time, ros_clock
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.ros.reconfigure import ReconfigureServer
from sk_tracking.rules.hand import select_hand


class HandFollowerNode:
    def __init__(self, config):
        self.follower = config.follower
        self.names = config.names
        self.hand = config.hand
        self.horizontal_fov_deg = config.horizontal_fov_deg
        limits = config.limits
        self.clock = ros_clock()
        self.guard = TargetGuard(((limits.pan_min, limits.pan_max), (limits.tilt_min, limits.tilt_max)),
                                 config.max_speed_rps, clock=self.clock, **config.timing)
        self.rate_hz = config.timing['rate_hz']
        self.reader = HolisticReader()
        self.lock = threading.Lock()
        self.last = None  # (centre px or None, width, height)
        self.centre_pub = rospy.Publisher('hand_centre', PointStamped, queue_size=5)
        self.info_pub = rospy.Publisher('hand_centre/camera_info', CameraInfo, queue_size=1, latch=True)
        self.joint_pub = rospy.Publisher('pan_tilt/command', JointState, queue_size=1)
        self.loop = GuardLoop(self.guard, tick=self.on_tick, name='hand_follower').start()
        self.reconfigure = ReconfigureServer(gain_tunables(self.follower.gains()),
                                             lambda values: self.follower.tune(**values), self.follower.gains,
                                             lock=self.lock, what='hand follower')
        rospy.Subscriber('H_Topic', Holistic, self.on_holistic, queue_size=1)

    def on_holistic(self, msg):
        read = self.reader.read_or_warn(msg, 'H_Topic')
        if read is None or not msg.width or not msg.height:
            return
        _, hand = select_hand(read[1], self.hand)
        centre = hand_centre_px(hand, msg.width, msg.height) if hand is not None else None
        if centre is not None:
            point = PointStamped()
            point.header = msg.header
            point.point.x, point.point.y = centre
            self.centre_pub.publish(point)
            k, p = pinhole_matrices(msg.width, msg.height, self.horizontal_fov_deg)
            info = CameraInfo(header=msg.header, width=msg.width, height=msg.height, distortion_model='plumb_bob',
                              D=[0.0] * 5, K=k, R=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], P=p)
            self.info_pub.publish(info)
        with self.lock:
            self.last = (centre, msg.width, msg.height)
        self.guard.feed(input_time(msg.header.stamp))

    def on_tick(self):
        now = self.clock()
        with self.lock:
            centre, width, height = (None, 1, 1) if self.last is None else self.last
            if not self.guard.fresh(now):
                centre = None  # stale: hold still
            wanted = self.follower.update(centre, width, height, 1.0 / self.rate_hz)
        target = self.guard.limit(wanted, now)
        if target is None:
            return
        msg = JointState(name=self.names, position=list(target))
        msg.header.stamp = rospy.Time.now()
        self.joint_pub.publish(msg)


def main():
    init_node('hand_follower')
    config = build_or_exit(lambda: follower_config(private_lookup))
    HandFollowerNode(config)
    rospy.spin()


if __name__ == '__main__':
    main()
