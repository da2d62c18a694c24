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
from ros_helpers import Collector, RosoutLog, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.msg import Alarm, Gesture, Holistic  # noqa: E402
from sk_tracking.perception.landmark_detector import Detection, LandmarkDetector  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402
from sk_tracking.ros.convert import to_holistic  # noqa: E402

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
        cls.twists = Collector('fall/cmd_vel', Twist)
        cls.standing = detect()
        cls.lying = detect(cv2.ROTATE_90_CLOCKWISE)
        cls.log = RosoutLog()
        wait_for_connections(cls.pub, 2)  # posture_control and fall_detector
        for collector in (cls.gestures, cls.alarms, cls.twists):
            wait_for_connections(collector.sub)
        cls.log.wait_connected('/posture_control')

    def send_until(self, detection, collector, until, what, rate_hz=15):
        """Publishes ``detection`` at ``rate_hz`` until ``until(collector's messages)``.

        Both nodes keep only the newest frame (queue_size 1), so on a busy machine some
        frames are skipped: the test sends until the state is reached, not a fixed count.
        """
        def observe():
            self.pub.publish(to_holistic(LAYOUT, detection, rospy.Time.now()))
            return collector.messages()
        return wait_for(observe, until, what='%s on %s' % (what, collector.topic), period_s=1.0 / rate_hz)

    def test_1_posture_left_arm_after_hold_and_empty_when_nobody(self):
        self.gestures.take()
        raised = Detection({'pose': figure(left_wrist=(400, 20))}, W, H, 0.0)
        self.send_until(raised, self.gestures, lambda gs: gs and gs[-1].action == 'LEFT', 'a LEFT gesture')
        actions = [g.action for g in self.gestures.take()]
        self.assertEqual(actions[:2], ['', ''], actions)  # held for 3 frames first
        self.send_until(None, self.gestures, lambda gs: gs and (gs[-1].name, gs[-1].action) == ('', ''),
                        'an empty gesture when nobody is seen')

    def test_2_posture_drops_malformed(self):
        self.gestures.take()
        bad = to_holistic(LAYOUT, self.standing, rospy.Time.now())
        bad.H_Key = bad.H_Key[:10]
        self.pub.publish(bad)
        # The node says it dropped it; a good frame sent after that is answered, the bad one never.
        self.log.wait_for_line('/posture_control', 'dropping malformed Holistic message')
        gestures = self.send_until(self.standing, self.gestures, bool, 'a gesture for a good frame')
        self.assertNotIn(bad.header.stamp, [g.header.stamp for g in gestures])

    def test_3_fall_alarm_sway_and_recovery(self):
        self.send_until(self.standing, self.alarms, lambda al: not al or not al[-1].active, 'no active alarm')
        self.alarms.take(), self.twists.take()
        self.send_until(self.lying, self.alarms, lambda al: al and al[-1].active, 'an active alarm')
        self.assertEqual(self.alarms.messages()[-1].frequency_hz, 1000.0)
        self.send_until(self.lying, self.twists, lambda ts: {0.2, -0.2} <= {t.linear.x for t in ts},
                        'the sway forward and back (0.2 and -0.2 m/s)')
        self.send_until(self.standing, self.alarms, lambda al: al and not al[-1].active, 'the alarm cleared')
        self.twists.wait_for(lambda ts: ts and ts[-1].linear.x == 0.0, 'a zero Twist once the person is up')

    def test_4_sway_stops_when_landmarks_stop(self):
        self.twists.take()
        self.send_until(self.lying, self.twists, lambda ts: any(t.linear.x != 0.0 for t in ts), 'the sway')
        # No more landmarks: the timeout (timeout_s 1.0) stops the sway with one zero Twist...
        self.twists.wait_for(lambda ts: ts and ts[-1].linear.x == 0.0, 'a zero Twist after the landmarks stop')
        self.twists.take()
        # ...repeated stop_repeats (3) times in all, one period apart (the safety layer's
        # stop), and then cmd_vel stays silent. Bounded waits: silence cannot be polled for.
        rospy.sleep(1.0)
        rest = self.twists.take()
        self.assertLessEqual(len(rest), 2)
        self.assertTrue(all(t.linear.x == 0.0 for t in rest), rest)
        rospy.sleep(1.0)
        self.assertEqual(self.twists.take(), [])
        self.send_until(self.standing, self.alarms, lambda al: al and not al[-1].active, 'the alarm cleared')

if __name__ == '__main__':
    rospy.init_node('body_nodes_test')
    rostest.rosrun('sk_tracking', 'body_nodes', BodyNodesTest)
