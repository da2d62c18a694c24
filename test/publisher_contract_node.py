#!/usr/bin/env python3
"""Checks what the holistic publisher sends on H_Topic (see publisher_*.test)."""

import threading
import unittest

import cv2
import numpy as np
import rospy
import rostest
from cv_bridge import CvBridge
from sensor_msgs.msg import Image

from sk_tracking.msg import Holistic


class Collector:
    def __init__(self):
        self.messages = []
        self.cond = threading.Condition()
        rospy.Subscriber('H_Topic', Holistic, self.on_msg, queue_size=100)

    def on_msg(self, msg):
        with self.cond:
            self.messages.append(msg)
            self.cond.notify_all()

    def wait_for(self, predicate, timeout_s):
        deadline = rospy.get_time() + timeout_s
        with self.cond:
            while not predicate(self.messages):
                remaining = deadline - rospy.get_time()
                if remaining <= 0 or rospy.is_shutdown():
                    return False
                self.cond.wait(min(remaining, 0.2))
        return True


class PublisherVideoTest(unittest.TestCase):
    def test_messages_have_a_fixed_layout_and_increasing_stamps(self):
        n = rospy.get_param('~n_messages', 25)
        collector = Collector()
        self.assertTrue(collector.wait_for(lambda m: len(m) >= n, 60), 'too few messages on H_Topic')
        msgs = collector.messages[:n]
        for msg in msgs:
            self.assertEqual(list(msg.parts), ['right_hand', 'left_hand', 'pose'])
            self.assertEqual(len(msg.H_Key), 4 * (21 + 21 + 33))
            self.assertEqual(len(msg.present), 3)
            self.assertEqual((msg.width, msg.height), (rospy.get_param('~width'), rospy.get_param('~height')))
            self.assertEqual(msg.Name, '')
            # An absent part is zero-filled, never stale numbers.
            for i, (part, size) in enumerate((('right_hand', 21), ('left_hand', 21), ('pose', 33))):
                start = sum((21, 21, 33)[:i]) * 4
                values = np.array(msg.H_Key[start:start + 4 * size])
                if not msg.present[i]:
                    self.assertFalse(values.any(), '%s absent but not zero' % part)
        stamps = [m.header.stamp.to_sec() for m in msgs]
        self.assertTrue(all(b > a for a, b in zip(stamps, stamps[1:])), 'stamps must increase')
        self.assertGreater(sum(m.present[2] for m in msgs), n // 2, 'the people in the video were not found')


class PublisherImageTopicTest(unittest.TestCase):
    def test_blank_frames_are_all_absent_and_a_photo_has_a_pose(self):
        collector = Collector()
        pub = rospy.Publisher('camera/image_raw', Image, queue_size=1)
        bridge = CvBridge()
        blank = bridge.cv2_to_imgmsg(np.full((480, 640, 3), 255, np.uint8), encoding='bgr8')
        rate = rospy.Rate(10)
        deadline = rospy.get_time() + 60
        while len(collector.messages) < 5 and rospy.get_time() < deadline and not rospy.is_shutdown():
            blank.header.stamp = rospy.Time.now()
            pub.publish(blank)
            rate.sleep()
        self.assertGreaterEqual(len(collector.messages), 5, 'no messages for blank frames')
        for msg in collector.messages[:5]:
            self.assertEqual(list(msg.parts), ['pose'])
            self.assertEqual(list(msg.present), [False])
            self.assertEqual(len(msg.H_Key), 4 * 33)
            self.assertFalse(any(msg.H_Key))
            self.assertEqual((msg.width, msg.height), (640, 480))
        photo = cv2.imread(rospy.get_param('~photo'))
        image = bridge.cv2_to_imgmsg(photo, encoding='bgr8')
        start = len(collector.messages)
        deadline = rospy.get_time() + 60
        found = False
        while not found and rospy.get_time() < deadline and not rospy.is_shutdown():
            image.header.stamp = rospy.Time.now()
            pub.publish(image)
            rate.sleep()
            found = any(m.present[0] for m in collector.messages[start:])
        self.assertTrue(found, 'no pose found in the photo sent on the image topic')
        with_pose = next(m for m in collector.messages[start:] if m.present[0])
        self.assertEqual((with_pose.width, with_pose.height), (photo.shape[1], photo.shape[0]))


if __name__ == '__main__':
    rospy.init_node('publisher_contract')
    mode = rospy.get_param('~mode')
    case = {'video': PublisherVideoTest, 'image_topic': PublisherImageTopicTest}[mode]
    rostest.rosrun('sk_tracking', 'publisher_' + mode, case)
