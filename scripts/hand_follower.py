#!/usr/bin/env python3
"""Follows the hand with a pan-tilt: hand centre from ``H_Topic`` -> PID -> joint targets.

Publishes ``hand_centre`` (geometry_msgs/PointStamped, pixels; nothing when no hand),
``hand_centre/camera_info`` (sensor_msgs/CameraInfo: the image size and an ideal pinhole K
and P from it and ``horizontal_fov_deg``, default 60; not a calibration, no distortion)
and ``pan_tilt/command`` (sensor_msgs/JointState: joints ``pan_joint``/``tilt_joint``
names as parameters, positions in rad, inside the limits). When the hand is lost or no
message arrives for ``timeout_s`` the targets hold still. The six PID gains
(``pan_kp`` ... ``tilt_kd``) can be changed while it runs (dynamic_reconfigure in ``~``).
"""

import threading

import rospy
from geometry_msgs.msg import PointStamped
from sensor_msgs.msg import CameraInfo, JointState

from sk_tracking.control.pan_tilt import JointLimits, PanTiltError, PanTiltFollower, hand_centre_px
from sk_tracking.control.pid import PID, PIDError
from sk_tracking.core.params import ParameterError
from sk_tracking.msg import Holistic
from sk_tracking.perception.image_geometry import ImageGeometryError, pinhole_matrices
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.demo import NodeParams, build_or_exit
from sk_tracking.ros.reconfigure import ReconfigureServer
from sk_tracking.rules.hand import HAND_CHOICES, select_hand


class HandFollowerNode:
    def __init__(self, p):
        speed = p.number('max_speed_rps', 1.5, 0.0)
        pids = [PID(p.number(axis + '_kp', 1.5, 0.0), p.number(axis + '_ki', 0.2, 0.0),
                    p.number(axis + '_kd', 0.02, 0.0), -speed, speed) for axis in ('pan', 'tilt')]
        limits = JointLimits(p.number('pan_min', -1.57), p.number('pan_max', 1.57),
                             p.number('tilt_min', -0.5), p.number('tilt_max', 0.8))
        self.follower = PanTiltFollower(pids[0], pids[1], limits, (p.number('pan_home', 0.0),
                                                                  p.number('tilt_home', 0.0)))
        self.names = [p.text('pan_joint', 'pan_joint'), p.text('tilt_joint', 'tilt_joint')]
        self.hand = p.text('hand', 'any', HAND_CHOICES)
        self.timeout_s = p.number('timeout_s', 0.5, 0.05)
        self.horizontal_fov_deg = p.number('horizontal_fov_deg', 60.0)
        pinhole_matrices(640, 480, self.horizontal_fov_deg)  # refuses a bad field of view now, not per frame
        self.reader = HolisticReader()
        self.lock = threading.Lock()
        self.last = None  # (time s, centre px or None, width, height)
        self.centre_pub = rospy.Publisher('hand_centre', PointStamped, queue_size=5)
        self.info_pub = rospy.Publisher('hand_centre/camera_info', CameraInfo, queue_size=1, latch=True)
        self.joint_pub = rospy.Publisher('pan_tilt/command', JointState, queue_size=1)
        rospy.Subscriber('H_Topic', Holistic, self.on_holistic, queue_size=1)
        self.rate_hz = p.number('rate_hz', 30.0, 1.0, 200.0)
        self.reconfigure = ReconfigureServer(self.follower.tunables(), lambda values: self.follower.tune(**values),
                                             self.follower.gains, lock=self.lock, what='hand follower')
        rospy.Timer(rospy.Duration(1.0 / self.rate_hz), self.on_timer)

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
            self.last = (rospy.get_time(), centre, msg.width, msg.height)

    def on_timer(self, _event):
        with self.lock:
            now = rospy.get_time()
            centre, width, height = (None, 1, 1) if self.last is None else self.last[1:]
            if self.last is not None and now - self.last[0] > self.timeout_s:
                centre = None  # stale: hold still
            target = self.follower.update(centre, width, height, 1.0 / self.rate_hz)
        msg = JointState(name=self.names, position=list(target))
        msg.header.stamp = rospy.Time.now()
        self.joint_pub.publish(msg)


def main():
    rospy.init_node('hand_follower')
    build_or_exit(lambda: HandFollowerNode(NodeParams()), (ParameterError, PIDError, PanTiltError, ImageGeometryError))
    rospy.spin()


if __name__ == '__main__':
    main()
