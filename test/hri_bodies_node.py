#!/usr/bin/env python3
"""rostest node: the operator publisher's REP 155 body topics on real photos.

- ``test_bodies_topics_then_one_leaves`` (registry media, runs on a fresh clone): two
  people side by side (the astronaut and her mirror image) give two ids on
  ``humans/bodies/tracked`` (five letters of the run, then a counter), each with a
  ``humans/bodies/<id>/roi`` (RegionOfInterest inside the image, on its own half) and a
  ``skeleton2d`` (18 points in [0, 1], the nose inside the body's roi) of the advertised
  types; ``tracked_people`` carries the same ids and boxes; ``/diagnostics`` has
  ``mediapipe: perception`` about the image topic. Then one leaves: their id drops out
  of the list and, once gone ``body_topics_timeout_s``, their publishers are unregistered
  while the other's stay.
- ``test_operator_has_a_body_frame`` (../shared/media): a person who raises both arms
  claims control; TF ``camera -> body_<their id>`` and their skeleton2d has both wrists
  above the shoulders. One person only: with two, each is checked for the claim every
  other frame, and on this shared machine (about 1.4 frames/s under a load of 15) the
  checks of one person come further apart than the arbiter's ``max_gap_s`` (1 s), so
  the hold never completes.
"""

import os
import re
import sys
import unittest

import cv2
import numpy as np
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import RegionOfInterest
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from media import REGISTRY_MEDIA, SHARED_MEDIA  # noqa: E402
from operator_chain_node import Camera, load  # noqa: E402
from ros_helpers import DEADLINE_S, Collector, publishers_of, wait_for  # noqa: E402

from sk_tracking.msg import TrackedPeople  # noqa: E402
from sk_tracking.ros.hri_bodies import MSG_PACKAGE, IdsList, Skeleton2D  # noqa: E402

NS = '/humans/bodies'
ID = re.compile(r'^[a-z]{5}[1-9][0-9]*$')
NODE = '/mediapipe'
#: People are found on a busy machine within this (MediaPipe's start, two detectors a frame).
FIND_S = 90.0


def advertised():
    return dict(rospy.get_published_topics())


def inside(roi, width, height):
    return roi.width > 0 and roi.height > 0 and roi.x_offset + roi.width <= width \
        and roi.y_offset + roi.height <= height


class HriBodiesTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.camera = Camera()
        cls.tracked = Collector(NS + '/tracked', IdsList)

    @classmethod
    def tearDownClass(cls):
        cls.camera.close()

    def two_ids(self):
        msgs = self.tracked.wait_for(lambda ms: ms and len(ms[-1].ids) == 2, 'two tracked bodies', FIND_S)
        return msgs[-1]

    def test_bodies_topics_then_one_leaves(self):
        astronaut = load(os.path.join(REGISTRY_MEDIA, 'astronaut.png'), 400)
        pair = np.hstack([astronaut, cv2.flip(astronaut, 1)])
        height, width = pair.shape[:2]
        self.tracked.take()
        self.camera.show(pair)
        ids = self.two_ids().ids
        self.assertTrue(all(ID.match(i) for i in ids), ids)
        self.assertEqual(len({i[:5] for i in ids}), 1, 'one prefix per run: %s' % ids)
        # Types as advertised to the master.
        types = wait_for(advertised, lambda t: all('%s/%s/skeleton2d' % (NS, i) in t for i in ids), DEADLINE_S,
                         'per-body topics advertised')
        self.assertEqual(types[NS + '/tracked'], MSG_PACKAGE + '/IdsList')
        for body_id in ids:
            self.assertEqual(types['%s/%s/roi' % (NS, body_id)], 'sensor_msgs/RegionOfInterest')
            self.assertEqual(types['%s/%s/skeleton2d' % (NS, body_id)], MSG_PACKAGE + '/Skeleton2D')
        # Each body's roi: inside the image, one on each half.
        rois, skeletons = {}, {}
        for body_id in ids:
            rois[body_id] = Collector('%s/%s/roi' % (NS, body_id), RegionOfInterest)
            skeletons[body_id] = Collector('%s/%s/skeleton2d' % (NS, body_id), Skeleton2D)
        last = {}
        for body_id in ids:
            got = rois[body_id].wait_for(lambda ms: len(ms) >= 3, 'rois of %s' % body_id, FIND_S)
            self.assertTrue(all(inside(r, width, height) for r in got), got[:3])
            last[body_id] = got[-1]
        centres = sorted((r.x_offset + r.width / 2.0, i) for i, r in last.items())
        self.assertLess(centres[0][0], width / 2.0)
        self.assertGreater(centres[1][0], width / 2.0)
        left_id, right_id = centres[0][1], centres[1][1]
        # Skeletons: while nobody holds control each person's crop is checked in turn.
        for body_id in ids:
            msg = skeletons[body_id].wait_for(lambda ms: ms, 'a skeleton2d of %s' % body_id, FIND_S)[-1]
            self.assertEqual(len(msg.skeleton), 18)
            self.assertTrue(all(0 <= p.x <= 1 and 0 <= p.y <= 1 and 0 <= p.c <= 1 for p in msg.skeleton))
            nose, roi = msg.skeleton[Skeleton2D.NOSE], last[body_id]
            self.assertGreater(nose.c, 0.5)
            self.assertTrue(roi.x_offset <= nose.x * width <= roi.x_offset + roi.width
                            and roi.y_offset <= nose.y * height <= roi.y_offset + roi.height,
                            'the nose of %s (%.0f, %.0f) is not in their roi %s'
                            % (body_id, nose.x * width, nose.y * height, roi))
        # Our own list: the same ids, the same boxes, first_seen a time before the frame.
        people = Collector('tracked_people', TrackedPeople).wait_for(
            lambda ms: ms and len(ms[-1].people) == 2, 'two people on tracked_people')[-1]
        self.assertEqual(sorted(p.id for p in people.people), sorted(ids))
        for p in people.people:
            self.assertTrue(inside(p.body, width, height) and inside(p.face, width, height), p)
            self.assertTrue(0 < p.first_seen.to_sec() <= people.header.stamp.to_sec(), p.first_seen)
        # The publisher's status: named one way, about its image topic.
        diagnostics = Collector('/diagnostics', DiagnosticArray)
        status = wait_for(lambda: next((s for a in diagnostics.messages() for s in a.status
                                        if s.name == 'mediapipe: perception'), None), bool, DEADLINE_S,
                          'a "mediapipe: perception" status')
        self.assertEqual(status.hardware_id, 'image topic /camera/image_raw')
        # The right-hand person leaves: listed no more, then their publishers go.
        self.camera.show(np.hstack([astronaut, np.full_like(astronaut, 90)]))
        self.tracked.wait_for(lambda ms: ms and list(ms[-1].ids) == [left_id], 'only %s tracked' % left_id, FIND_S)
        for kind in ('roi', 'skeleton2d'):
            wait_for(lambda: publishers_of('%s/%s/%s' % (NS, right_id, kind)), lambda nodes: NODE not in nodes,
                     DEADLINE_S, 'the publisher of %s/%s/%s unregistered' % (NS, right_id, kind))
            self.assertIn(NODE, publishers_of('%s/%s/%s' % (NS, left_id, kind)), 'the one still here lost %s' % kind)

    def test_operator_has_a_body_frame(self):
        if not os.path.isdir(SHARED_MEDIA):
            self.skipTest('../shared/media is absent (a fresh clone): no photo of the claim gesture')
        body = os.path.join(SHARED_MEDIA, 'body')
        up = load(os.path.join(body, 'arms_up__tfjs_pose1_f60.jpg'))
        operator = Collector('operator', String)
        tf = Collector('/tf', TFMessage)
        self.tracked.take()
        self.camera.show(up)
        operator_id = operator.wait_for(lambda ms: ms and ms[-1].data, 'someone claims control', FIND_S)[-1].data
        self.assertTrue(ID.match(operator_id), operator_id)
        self.assertIn(operator_id, self.tracked.wait_for(lambda ms: ms, 'the tracked list')[-1].ids)
        frame = 'body_' + operator_id
        found = tf.wait_for(lambda ms: any(t.child_frame_id == frame for m in ms for t in m.transforms),
                            'TF %s' % frame)
        parents = {t.header.frame_id for m in found for t in m.transforms if t.child_frame_id == frame}
        self.assertEqual(parents, {'camera'})
        skeleton = Collector('%s/%s/skeleton2d' % (NS, operator_id), Skeleton2D).wait_for(
            lambda ms: ms, 'the operator\'s skeleton2d')[-1].skeleton
        for wrist, shoulder in ((Skeleton2D.RIGHT_WRIST, Skeleton2D.RIGHT_SHOULDER),
                                (Skeleton2D.LEFT_WRIST, Skeleton2D.LEFT_SHOULDER)):
            self.assertLess(skeleton[wrist].y, skeleton[shoulder].y, 'arms up: wrists above the shoulders')


if __name__ == '__main__':
    rospy.init_node('hri_bodies_test')
    rostest.rosrun('sk_tracking', 'hri_bodies', HriBodiesTest, sys.argv)
