#!/usr/bin/env python3
"""rostest: real hand landmarks, as Holistic messages, fly the simulated drone.

The hands come from MediaPipe Hands on the shared ASL video (../shared/media), run once
per test: the first frame the drone rule set names thumb, one, L and fist gives that
gesture's message. Skips when the shared media are absent.
"""

import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from std_msgs.msg import String

HERE = os.path.dirname(os.path.realpath(__file__))  # the repository, not the workspace link
sys.path.insert(0, HERE)
os.environ.setdefault('SK_TRACKING_SHARED_MEDIA', os.path.join(os.path.dirname(os.path.dirname(HERE)), 'shared', 'media'))
import media  # noqa: E402  (test helpers beside this file)
from ros_helpers import publish_taken, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.msg import Holistic  # noqa: E402
from sk_tracking.perception.landmark_detector import Detection  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402
from sk_tracking.ros.convert import to_holistic  # noqa: E402
from sk_tracking.rules.hand import ExtensionRules  # noqa: E402

VIDEO = 'video/asl_hand_13s__tfjs.mp4'
WANTED = ('thumb', 'one', 'L', 'fist')
LAYOUT = Layout(('right_hand', 'left_hand'))


def real_hand_messages():
    """gesture -> Holistic message with that real hand; 'nobody' -> all-absent message."""
    if not os.path.isdir(media.SHARED_MEDIA):
        return None
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    from sk_tracking.perception.source_registry import open_source
    rules, found = ExtensionRules(), {}
    with open_source(os.path.join(media.SHARED_MEDIA, VIDEO)) as source, \
            LandmarkDetector('hands', LAYOUT.parts) as detector:
        for frame in source:
            det = detector.process(frame.image)
            for side, hand in det.landmarks.items():
                if hand is not None:
                    g = rules.classify(hand, det.width, det.height).gesture
                    if g in WANTED and g not in found:
                        found[g] = det
            if len(found) == len(WANTED) or frame.index > 200:
                break
    msgs = {g: to_holistic(LAYOUT, d, rospy.Time(0)) for g, d in found.items()}
    msgs['nobody'] = to_holistic(LAYOUT, Detection({}, 640, 480, 0.0), rospy.Time(0))
    return msgs


class DroneFlight(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('drone_flight_test')
        cls.msgs = real_hand_messages()
        cls.lock = threading.Lock()
        cls.events, cls.state, cls.odom = [], None, None
        cls.pub = rospy.Publisher('H_Topic', Holistic, queue_size=10)
        rospy.Subscriber('drone_events', String, cls.on_event)
        rospy.Subscriber('drone_state', String, cls.on_state)
        rospy.Subscriber('drone/odom', Odometry, cls.on_odom)
        wait_for_connections(cls.pub)

    @classmethod
    def on_event(cls, msg):
        with cls.lock:
            cls.events.append(msg.data)

    @classmethod
    def on_state(cls, msg):
        with cls.lock:
            cls.state = msg.data

    @classmethod
    def on_odom(cls, msg):
        with cls.lock:
            cls.odom = msg

    def frame(self, gesture):
        msg = self.msgs[gesture]
        msg.header.stamp = rospy.Time.now()
        return msg

    def send(self, gesture, n, rate_hz=20.0):
        """Sends ``n`` frames, each once drone_control has taken the previous one in.

        drone_control keeps only the newest frame; without this a busy machine drops some
        and a hold of N frames is not reached.
        """
        for _ in range(n):
            publish_taken(self.pub, self.frame(gesture), '/drone_control')
            time.sleep(1.0 / rate_hz)

    def send_until(self, gesture, predicate, what, rate_hz=20.0):
        """Sends ``gesture`` frames until ``predicate()`` holds (checked under the lock)."""
        def observe():
            publish_taken(self.pub, self.frame(gesture), '/drone_control')
            with self.lock:
                return predicate(), list(self.events), self.state
        wait_for(observe, lambda got: got[0], what='%s (holds, events, state)' % what, period_s=1.0 / rate_hz)

    def x_and_speed(self):
        with self.lock:
            o = self.odom
        return (None, None) if o is None else (o.pose.pose.position.x, o.twist.twist.linear.x)

    def wait_for(self, predicate, what):
        """Waits until ``predicate()`` holds (checked under the lock)."""
        def observe():
            with self.lock:
                return predicate(), list(self.events), self.state
        wait_for(observe, lambda got: got[0], what='%s (holds, events, state)' % what)

    def assert_stays_still(self, duration_s=1.0):
        """A bounded wait: "does not move" cannot be polled for; the position must not change."""
        x = self.x_and_speed()[0]
        time.sleep(duration_s)
        self.assertAlmostEqual(self.x_and_speed()[0], x, places=6)

    def setUp(self):
        if self.msgs is None:
            self.skipTest('../shared/media is absent: no real hand landmarks for the flight')
        self.assertEqual(set(self.msgs), set(WANTED) | {'nobody'}, 'gestures missing from the ASL video')

    def test_a_takeoff_move_flip_land_and_hand_loss_stops_motion(self):
        self.wait_for(lambda: self.state == 'landed', 'the drone landed at start')
        self.send_until('thumb', lambda: self.state == 'flying', 'takeoff')
        self.wait_for(lambda: self.odom is not None, 'odometry')
        x0, _ = self.x_and_speed()
        self.send_until('one', lambda: self.odom.twist.twist.linear.x > 0.2 and self.odom.pose.pose.position.x - x0 > 0.15,
                        'moving forward faster than 0.2 m/s, 0.15 m on')
        self.send_until('nobody', lambda: self.odom.twist.twist.linear.x == 0.0, 'stopped once the hand left')
        self.assert_stays_still()
        self.send_until('L', lambda: 'flip l' in self.events, 'a left flip')
        self.send('fist', 5)  # five land detections are not enough (hold_frames 6)...
        time.sleep(0.5)       # ...so it stays flying: a bounded wait, nothing to poll for
        self.assertEqual(self.state, 'flying')
        self.send('fist', 3)
        self.wait_for(lambda: self.state == 'landed', 'landing after eight fists')
        with self.lock:
            self.assertEqual(self.events, ['takeoff', 'flip l', 'land'])

    def test_b_silent_source_stops_motion(self):
        self.send_until('thumb', lambda: self.state == 'flying', 'takeoff')
        self.send_until('one', lambda: self.odom.twist.twist.linear.x > 0.2, 'moving forward faster than 0.2 m/s')
        # No messages at all: the controller's timeout (timeout_s in drone_flight.test) zeroes cmd_vel.
        self.wait_for(lambda: self.odom.twist.twist.linear.x == 0.0, 'stopped once the frames stop')
        self.assert_stays_still()

if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'drone_flight', DroneFlight)
