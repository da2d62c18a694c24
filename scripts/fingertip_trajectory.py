#!/usr/bin/env python3
"""Fingertip trajectory game: "one" held starts drawing with the index tip, "five" clears.

Subscribes ``H_Topic`` (sk_tracking/Holistic) and, for drawing on, ``image``
(sensor_msgs/Image, newest frame only; a black canvas of the message's size without it).
Publishes ``trajectory`` (nav_msgs/Path in normalised image coordinates: x = pixel x /
width, y = pixel y / height, both 0..1, z = 0, frame ``frame_id``, default
``camera_image``; MediaPipe gives no depth, so there are no metres to give),
``trajectory_image`` (sensor_msgs/Image) and ``trajectory_state`` (std_msgs/String).
"""

import threading

import numpy as np
import rospy
from cv_bridge import CvBridge
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Path
from sensor_msgs.msg import Image
from std_msgs.msg import String

from sk_tracking.msg import Holistic
from sk_tracking.perception.drawing import draw_text_box
from sk_tracking.perception.image_geometry import normalised_points
from sk_tracking.perception.landmarks import Hand
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.image_source import TopicImageError, to_bgr
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.rules.fingertip import draw_trajectory
from sk_tracking.rules.fingertip_config import fingertip_config
from sk_tracking.rules.hand import select_hand, to_pixels


class TrajectoryNode:
    def __init__(self, config):
        self.hand, self.frame_id = config.hand, config.frame_id
        self.rules, self.tracker = config.rules, config.tracker
        self.reader = HolisticReader(('right_hand', 'left_hand') if self.hand == 'any' else (self.hand,))
        self.bridge = CvBridge()
        self.lock = threading.Lock()
        self.image = None
        self.path_pub = rospy.Publisher('trajectory', Path, queue_size=1, latch=True)
        self.image_pub = rospy.Publisher('trajectory_image', Image, queue_size=1)
        self.state_pub = rospy.Publisher('trajectory_state', String, queue_size=1, latch=True)
        rospy.Subscriber('image', Image, self.on_image, queue_size=1, buff_size=2 ** 24)
        rospy.Subscriber('H_Topic', Holistic, self.on_holistic, queue_size=1)

    def on_image(self, msg):
        with self.lock:
            self.image = msg

    def on_holistic(self, msg):
        read = self.reader.read_or_warn(msg, 'H_Topic')
        if read is None:
            return
        _, hand = select_hand(read[1], self.hand)
        gesture, tip = '', None
        if hand is not None and msg.width and msg.height:
            gesture = self.rules.classify(hand, msg.width, msg.height).gesture
            tip = to_pixels(hand, msg.width, msg.height)[Hand.INDEX_FINGER_TIP]
        with self.lock:
            self.tracker.update(gesture, tip)
            points = list(self.tracker.points)
            state = self.tracker.state
            image_msg = self.image
        if msg.width and msg.height:
            self.path_pub.publish(self.to_path(normalised_points(points, msg.width, msg.height), msg.header.stamp))
        self.state_pub.publish(String(data=state))
        if self.image_pub.get_num_connections() > 0:
            self.publish_image(image_msg, msg, points, state, gesture)

    def to_path(self, points, stamp):
        path = Path()
        path.header.stamp, path.header.frame_id = stamp, self.frame_id
        for x, y in points:
            pose = PoseStamped()
            pose.header = path.header
            pose.pose.position.x, pose.pose.position.y = x, y
            pose.pose.orientation.w = 1.0
            path.poses.append(pose)
        return path

    def publish_image(self, image_msg, msg, points, state, gesture):
        canvas = None
        if image_msg is not None:
            try:
                canvas = to_bgr(self.bridge, image_msg).copy()
            except TopicImageError as exc:
                rospy.logwarn_throttle(5.0, 'drawing on a blank canvas: the input image is unusable: %s' % exc)
        if canvas is None:
            canvas = np.zeros((max(msg.height, 1), max(msg.width, 1), 3), np.uint8)
        draw_trajectory(canvas, points)
        draw_text_box(canvas, ['%s  %s' % (state, gesture or '-'), '%d points' % len(points)])
        out = self.bridge.cv2_to_imgmsg(canvas, 'bgr8')
        out.header = msg.header
        self.image_pub.publish(out)


def main():
    init_node('fingertip_trajectory')
    TrajectoryNode(build_or_exit(lambda: fingertip_config(private_lookup)))
    rospy.spin()


if __name__ == '__main__':
    main()
