#!/usr/bin/env python3
"""rostest of posture_control and fall_detector, fed Holistic messages made by MediaPipe
from real photos (a standing person, and the same photo turned 90 degrees: lying)."""

import os
import sys
import unittest

import cv2
import rospy
import rostest
from geometry_msgs.msg import Twist

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from body_synthetic import H, W, figure  # noqa: E402
from media import SHARED_MEDIA, REGISTRY_MEDIA  # noqa: E402
from sk_tracking.layout import Layout  # noqa: E402
from sk_tracking.msg import Alarm, Gesture, Holistic  # noqa: E402
from sk_tracking.perception import Detection, LandmarkDetector  # noqa: E402
from sk_tracking.ros.convert import to_holistic  # noqa: E402
from ros_helpers import Collector  # noqa: E402

LAYOUT = Layout(('pose',))


def photo_path():
    path = os.path.join(SHARED_MEDIA, 'body', 'arms_down__tfjs_pose1_f10.jpg')
    return path if os.path.exists(path) else os.path.join(REGISTRY_MEDIA, 'astronaut.png')


def detect(rotate=None):
    image = cv2.imread(photo_path())
    if rotate is not None:
        image = cv2.rotate(image, rotate)
    with LandmarkDetector('pose', ('pose',), static_image_mode=True) as d:
        return d.process(image)


class BodyNodesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.pub = rospy.Publisher('H_Topic', Holistic, queue_size=10)
        cls.gestures = Collector('gesture', Gesture)
        cls.alarms = Collector('alarm', Alarm)
        cls.twists = Collector('cmd_vel', Twist)
        cls.standing = detect()
        cls.lying = detect(cv2.ROTATE_90_CLOCKWISE)
        deadline = rospy.get_time() + 10
        while cls.pub.get_num_connections() < 2 and rospy.get_time() < deadline:
            rospy.sleep(0.1)

    def send(self, detection, n, rate_hz=15):
        for _ in range(n):
            self.pub.publish(to_holistic(LAYOUT, detection, rospy.Time.now()))
            rospy.sleep(1.0 / rate_hz)

    def test_1_posture_left_arm_after_hold_and_empty_when_nobody(self):
        self.gestures.take()
        raised = Detection({'pose': figure(left_wrist=(400, 20))}, W, H, 0.0)
        self.send(raised, 5)
        rospy.sleep(0.3)
        actions = [g.action for g in self.gestures.take()]
        self.assertEqual(actions[:2], ['', ''], actions)  # held for 3 frames first
        self.assertEqual(actions[-1], 'LEFT', actions)
        self.send(None, 2)
        rospy.sleep(0.3)
        last = self.gestures.take()[-1]
        self.assertEqual((last.name, last.action), ('', ''))

    def test_2_posture_drops_malformed(self):
        self.gestures.take()
        bad = to_holistic(LAYOUT, self.standing, rospy.Time.now())
        bad.H_Key = bad.H_Key[:10]
        self.pub.publish(bad)
        rospy.sleep(0.5)
        self.assertEqual(self.gestures.take(), [])

    def test_3_fall_alarm_sway_and_recovery(self):
        self.send(self.standing, 6)
        self.alarms.take(), self.twists.take()
        self.send(self.lying, 12)
        alarms = self.alarms.take()
        self.assertTrue(alarms and alarms[-1].active, alarms)
        self.assertEqual(alarms[-1].frequency_hz, 1000.0)
        speeds = [t.linear.x for t in self.twists.take()]
        self.assertIn(0.2, speeds)
        self.assertIn(-0.2, speeds)
        self.send(self.standing, 6)
        rospy.sleep(0.3)
        alarms = self.alarms.take()
        self.assertTrue(alarms and not alarms[-1].active, alarms)
        self.assertEqual(self.twists.take()[-1].linear.x, 0.0)

    def test_4_sway_stops_when_landmarks_stop(self):
        self.send(self.lying, 12)
        rospy.sleep(1.5)  # timeout_s is 1.0
        self.twists.take()
        rospy.sleep(0.5)
        self.assertEqual(self.twists.take(), [])  # silent after the zero
        self.send(self.standing, 6)


if __name__ == '__main__':
    rospy.init_node('body_nodes_test')
    rostest.rosrun('sk_tracking', 'body_nodes', BodyNodesTest)
