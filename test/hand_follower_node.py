#!/usr/bin/env python3
"""rostest: a real hand off-centre turns the simulated pan-tilt towards it, within the
limits; when the hand goes the targets hold still. Skips without ../shared/media."""

import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from sensor_msgs.msg import JointState

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
os.environ.setdefault('SK_TRACKING_SHARED_MEDIA', os.path.join(os.path.dirname(os.path.dirname(HERE)), 'shared', 'media'))
import media  # noqa: E402
from sk_tracking.layout import Layout  # noqa: E402
from sk_tracking.msg import Holistic  # noqa: E402
from sk_tracking.pan_tilt import hand_centre_px  # noqa: E402
from sk_tracking.perception import Detection  # noqa: E402
from sk_tracking.ros.convert import to_holistic  # noqa: E402

LAYOUT = Layout(('right_hand', 'left_hand'))


class HandFollower(unittest.TestCase):
    def setUp(self):
        path = os.path.join(media.SHARED_MEDIA, 'hands', 'index_up__tfjs_asl_f150.jpg')
        if not os.path.exists(path):
            self.skipTest('../shared/media is absent')
        import hand_media
        self.det = hand_media.detect_path(path)
        rospy.init_node('hand_follower_test')
        self.lock, self.joints, self.commands = threading.Lock(), None, []
        self.pub = rospy.Publisher('H_Topic', Holistic, queue_size=10)
        rospy.Subscriber('joint_states', JointState, lambda m: self.store('joints', m))
        rospy.Subscriber('pan_tilt/command', JointState, lambda m: self.store('commands', m))
        deadline = time.time() + 20
        while self.pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)

    def store(self, what, msg):
        with self.lock:
            if what == 'joints':
                self.joints = list(msg.position)
            else:
                self.commands.append(list(msg.position))

    def test_turns_towards_the_hand_within_limits_and_holds_when_it_goes(self):
        x, y = hand_centre_px(self.det.landmarks['right_hand'], self.det.width, self.det.height)
        msg = to_holistic(LAYOUT, self.det, rospy.Time(0))
        for _ in range(40):  # 2 s of the hand, standing still in the image
            msg.header.stamp = rospy.Time.now()
            self.pub.publish(msg)
            time.sleep(0.05)
        with self.lock:
            pan, tilt = self.commands[-1]
        # Right of centre -> pan down; above centre -> tilt up (and the reverse).
        self.assertEqual(pan < 0, x > self.det.width / 2.0, (x, pan))
        self.assertEqual(tilt > 0, y < self.det.height / 2.0, (y, tilt))
        with self.lock:
            every = list(self.commands)
        self.assertTrue(all(-0.3 <= p <= 0.3 and -0.2 <= t <= 0.2 for p, t in every), every[-1])
        nobody = to_holistic(LAYOUT, Detection({}, self.det.width, self.det.height, 0.0), rospy.Time.now())
        self.pub.publish(nobody)
        time.sleep(0.3)
        with self.lock:
            held = self.commands[-1]
        time.sleep(0.5)
        with self.lock:
            self.assertEqual(self.commands[-1], held)
            self.assertAlmostEqual(self.joints[0], held[0], places=3)


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'hand_follower_loop', HandFollower)
