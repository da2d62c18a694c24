#!/usr/bin/env python3
"""rostest: a real hand off-centre turns the simulated pan-tilt towards it, within the
limits; when the hand goes the targets hold still. Skips without ../shared/media."""

import math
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
from ros_helpers import wait_for, wait_for_connections  # noqa: E402

from sk_tracking.control.pan_tilt import hand_centre_px  # noqa: E402
from sk_tracking.msg import Holistic  # noqa: E402
from sk_tracking.perception.landmark_detector import Detection  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402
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
        subs = [rospy.Subscriber('joint_states', JointState, lambda m: self.store('joints', m)),
                rospy.Subscriber('pan_tilt/command', JointState, lambda m: self.store('commands', m))]
        for endpoint in [self.pub] + subs:
            wait_for_connections(endpoint)

    def store(self, what, msg):
        with self.lock:
            if what == 'joints':
                self.joints = list(msg.position)
            else:
                self.commands.append(list(msg.position))

    def test_turns_towards_the_hand_within_limits_and_holds_when_it_goes(self):
        x, y = hand_centre_px(self.det.landmarks['right_hand'], self.det.width, self.det.height)
        msg = to_holistic(LAYOUT, self.det, rospy.Time(0))
        sent = [0]

        def last_command():
            msg.header.stamp = rospy.Time.now()
            self.pub.publish(msg)
            sent[0] += 1
            with self.lock:
                return self.commands[-1] if self.commands else None
        # Right of centre -> pan down; above centre -> tilt up (and the reverse). At least
        # 40 frames (2 s at 20 Hz) of the hand standing still, so the targets run into the limits.
        wanted = (x > self.det.width / 2.0, y < self.det.height / 2.0)
        wait_for(last_command, lambda c: sent[0] >= 40 and c is not None and (c[0] < 0, c[1] > 0) == wanted,
                 what='a pan-tilt command towards the hand (pan < 0, tilt > 0) == %s' % (wanted,), period_s=0.05)
        with self.lock:
            every = list(self.commands)
        self.assertTrue(all(-0.3 <= p <= 0.3 and -0.2 <= t <= 0.2 for p, t in every), every[-1])
        nobody = to_holistic(LAYOUT, Detection({}, self.det.width, self.det.height, 0.0), rospy.Time.now())
        self.pub.publish(nobody)

        def settled():
            with self.lock:
                last = self.commands[-5:]
                return last, self.joints
        # The hand is gone: the targets stop changing and the pan-tilt gets there.
        last, _ = wait_for(settled, lambda got: got[1] is not None and all(c == got[0][-1] for c in got[0])
                           and abs(got[1][0] - got[0][-1][0]) < 1e-3,
                           what='the targets holding still and the pan reaching them (last 5 commands, joints)')
        held = last[-1]
        time.sleep(1.0)  # a bounded wait: "holds still" cannot be polled for
        with self.lock:
            self.assertEqual(self.commands[-1], held)
            self.assertAlmostEqual(self.joints[0], held[0], places=3)

    def test_camera_info_carries_a_pinhole_k_from_the_image_size_and_field_of_view(self):
        from sensor_msgs.msg import CameraInfo
        infos = []
        rospy.Subscriber('hand_centre/camera_info', CameraInfo, infos.append)
        msg = to_holistic(LAYOUT, self.det, rospy.Time(0))

        def latest():
            msg.header.stamp = rospy.Time.now()
            self.pub.publish(msg)
            return infos[-1] if infos else None
        info = wait_for(latest, lambda i: i is not None, what='a CameraInfo on hand_centre/camera_info')
        w, h = self.det.width, self.det.height
        f = (w / 2.0) / math.tan(math.radians(60.0) / 2.0)  # the node's default horizontal_fov_deg
        self.assertEqual((info.width, info.height), (w, h))
        for got, want in zip(info.K, [f, 0, w / 2.0, 0, f, h / 2.0, 0, 0, 1]):
            self.assertAlmostEqual(got, want, places=6)
        self.assertAlmostEqual(info.P[0], f, places=6)


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'hand_follower_loop', HandFollower)
