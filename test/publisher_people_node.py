#!/usr/bin/env python3
"""Checks the people in RViz: skeleton markers, TF body_<id> and the frame_id (publisher_people.test)."""

import os
import subprocess
import sys
import unittest

import cv2
import numpy as np
import rospy
import rostest
import tf2_ros
from cv_bridge import CvBridge
from sensor_msgs.msg import Image
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from ros_helpers import Collector, publish_taken, wait_for, wait_for_connections
from sk_tracking.msg import Holistic

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                      'scripts', 'holistic_publisher.py')
ODD_FRAME = 'odd_cam_optical_frame'


def people_markers(arrays, ns, action=Marker.ADD):
    """The (bones, joints) markers of namespace ``ns`` with ``action``, in arrival order."""
    found = []
    for array in arrays:
        by_id = {m.id: m for m in array.markers if m.ns == ns and m.action == action}
        if 0 in by_id and 1 in by_id:
            found.append((by_id[0], by_id[1]))
    return found


def with_bones(arrays, ns):
    return [(b, j) for b, j in people_markers(arrays, ns) if len(b.points) >= 20]


def deletes_all(arrays):
    return any(m.action == Marker.DELETEALL for array in arrays for m in array.markers)


def xyz(points):
    return np.array([[p.x, p.y, p.z] for p in points])


def body_stamps(tf_messages, child):
    return [t.header.stamp for msg in tf_messages for t in msg.transforms if t.child_frame_id == child]


def same_stamp(a, b):
    """Stamps equal up to the float seconds a frame's stamp goes through in the node."""
    return abs((a - b).to_sec()) < 1e-4


def up_axis(transform):
    """The body frame's z axis in the parent frame (the quaternion's third column)."""
    q = transform.transform.rotation
    x, y, z, w = q.x, q.y, q.z, q.w
    return np.array([2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)])


class PeopleVideoTest(unittest.TestCase):
    """The registry video: frame ``camera`` (the parameter's default), the body convention."""

    def test_skeleton_in_metres_tf_while_seen_and_deleted_at_the_end(self):
        holistic = Collector('H_Topic', Holistic)
        markers = Collector('skeleton', MarkerArray)
        tf_messages = Collector('/tf', TFMessage)
        buffer = tf2_ros.Buffer(cache_time=rospy.Duration(120))
        tf2_ros.TransformListener(buffer)

        arrays = markers.wait_for(lambda got: len(with_bones(got, 'body_b1')) >= 10, '10 skeletons with bones',
                                  timeout_s=90)
        bones, _ = with_bones(arrays, 'body_b1')[-1]
        # TF camera -> body_b1 is there while the person is seen: at the stamp of their skeleton.
        t = buffer.lookup_transform('camera', 'body_b1', bones.header.stamp, rospy.Duration(10))

        # The video ends: every skeleton is deleted.
        arrays = markers.wait_for(deletes_all, 'DELETEALL when the video ends', timeout_s=120)
        skeletons = with_bones(arrays, 'body_b1')
        for bones, joints in skeletons:
            for marker, kind in ((bones, Marker.LINE_LIST), (joints, Marker.SPHERE_LIST)):
                self.assertEqual(marker.header.frame_id, 'camera')
                self.assertEqual(marker.type, kind)
                self.assertAlmostEqual(marker.lifetime.to_sec(), 1.0)  # expires if the node dies
                self.assertEqual(len(marker.colors), len(marker.points))
            self.assertEqual(len(bones.points) % 2, 0)
        # Metres: the longest bone is a thigh or a shin; the person (jumping, crouching, legs not
        # always visible: the median over the video) is 1-2.2 m tall, upright (z up) and in front
        # of the camera (x forward).
        longest = [np.linalg.norm(xyz(b.points[0::2]) - xyz(b.points[1::2]), axis=1).max() for b, _ in skeletons]
        heights = [np.ptp(xyz(j.points)[:, 2]) for _, j in skeletons]
        rospy.loginfo('skeletons: longest bone median %.3f m, height median %.2f m (%.2f-%.2f)',
                      np.median(longest), np.median(heights), min(heights), max(heights))
        self.assertTrue(0.25 < np.median(longest) < 0.8, 'longest bone %.3f m' % np.median(longest))
        self.assertTrue(1.0 < np.median(heights) < 2.2, 'skeleton %.2f m tall' % np.median(heights))
        joints_m = np.vstack([xyz(j.points) for _, j in skeletons])
        self.assertTrue((joints_m[:, 0] > 1.0).all() and (joints_m[:, 0] < 15.0).all(), joints_m[:, 0])

        # The TF at the hips: inside that frame's skeleton, upright.
        at_tf = [j for b, j in skeletons if same_stamp(b.header.stamp, t.header.stamp)]
        self.assertTrue(at_tf, 'no skeleton at the TF stamp %s among %d (%s .. %s)' % (
            t.header.stamp, len(skeletons), skeletons[0][0].header.stamp, skeletons[-1][0].header.stamp))
        joints_m = xyz(at_tf[0].points)
        origin = np.array([t.transform.translation.x, t.transform.translation.y, t.transform.translation.z])
        self.assertTrue((origin > joints_m.min(axis=0) - 0.05).all() and (origin < joints_m.max(axis=0) + 0.05).all(),
                        (origin, joints_m.min(axis=0), joints_m.max(axis=0)))
        self.assertGreater(up_axis(t)[2], 0.7)

        # TF only for frames with a pose found (compared from the first Holistic message received).
        messages = holistic.messages()
        first = messages[0].header.stamp
        with_pose = {m.header.stamp for m in messages if m.present[list(m.parts).index('pose')]}
        stamps = [s for s in body_stamps(tf_messages.messages(), 'body_b1') if s >= first]
        self.assertGreater(len(stamps), 5)
        self.assertEqual([s for s in stamps if s not in with_pose], [], 'TF without a pose in the frame')
        self.assertFalse(messages[-1].present[list(messages[-1].parts).index('pose')], 'the last message is nobody')


class PeopleTopicTest(unittest.TestCase):
    """An image topic whose frame_id is unusual: every output carries it."""

    ns = '/topic_cam/'

    def setUp(self):
        self.bridge = CvBridge()
        self.holistic = Collector(self.ns + 'H_Topic', Holistic)
        self.markers = Collector(self.ns + 'skeleton', MarkerArray)
        self.annotated = Collector(self.ns + 'annotated_image', Image)
        self.tf_messages = Collector('/tf', TFMessage)
        self.pub = rospy.Publisher(self.ns + 'image_raw', Image, queue_size=1)
        wait_for_connections(self.pub)
        wait_for_connections(self.annotated.sub)
        wait_for_connections(self.markers.sub)

    def image(self, bgr):
        msg = self.bridge.cv2_to_imgmsg(bgr, encoding='bgr8')
        msg.header.frame_id = ODD_FRAME
        msg.header.stamp = rospy.Time.now()
        return msg

    def exchange(self, bgr):
        """Sends one image and returns its Holistic message (one frame at a time: none is dropped)."""
        msg = self.image(bgr)
        publish_taken(self.pub, msg, self.ns + 'mediapipe')
        stamp = msg.header.stamp
        return wait_for(lambda: [m for m in self.holistic.messages() if same_stamp(m.header.stamp, stamp)], bool,
                        what='the Holistic message of the image sent at %s' % stamp)[0]

    def test_image_frame_id_everywhere_and_the_skeleton_goes_with_the_person(self):
        photo = cv2.imread(rospy.get_param('~photo'))
        buffer = tf2_ros.Buffer(cache_time=rospy.Duration(120))
        tf2_ros.TransformListener(buffer)

        found = wait_for(lambda: self.exchange(photo), lambda msg: msg.present[0], timeout_s=60,
                         what='a pose found in the photo on the image topic')
        self.assertEqual(found.header.frame_id, ODD_FRAME)
        arrays = self.markers.wait_for(lambda got: with_bones(got, 'body_topic1'), 'the skeleton of the photo')
        bones, _ = with_bones(arrays, 'body_topic1')[0]
        self.assertEqual(bones.header.frame_id, ODD_FRAME)
        self.assertEqual(bones.lifetime.to_sec(), 0.0)
        image = self.annotated.wait_for(lambda got: [m for m in got if same_stamp(m.header.stamp, found.header.stamp)],
                                        'the annotated photo')
        self.assertEqual(image[-1].header.frame_id, ODD_FRAME)
        t = buffer.lookup_transform(ODD_FRAME, 'body_topic1', found.header.stamp, rospy.Duration(10))
        self.assertEqual(t.header.frame_id, ODD_FRAME)
        # "auto" reads *_optical_frame as optical: z forward, y down, so "up" is -y.
        self.assertGreater(t.transform.translation.z, 0.3)
        self.assertLess(up_axis(t)[1], -0.7)
        self.assertTrue((xyz(bones.points)[:, 2] > 0.3).all())

        # The person leaves (a blank frame): their markers are deleted, the TF stops.
        blank = np.full(photo.shape, 255, np.uint8)
        after = [self.exchange(blank) for _ in range(4)]
        self.markers.wait_for(lambda got: people_markers(got, 'body_topic1', Marker.DELETE),
                              'DELETE of the markers of body_topic1')
        self.assertTrue(all(m.header.frame_id == ODD_FRAME and not any(m.present) for m in after),
                        [(m.header.frame_id, m.present) for m in after])
        since = after[0].header.stamp - rospy.Duration(1e-4)
        self.assertEqual([s for s in body_stamps(self.tf_messages.messages(), 'body_topic1') if s >= since], [],
                         'TF of a person no longer seen')

    def test_bad_skeleton_parameters_exit_2_naming_them(self):
        for name, value in (('horizontal_fov_deg', '0'), ('body_id', 'a/b'), ('camera_convention', 'sideways'),
                            ('marker_lifetime_s', '-1'), ('publish_tf', 'perhaps')):
            proc = subprocess.run([sys.executable, SCRIPT, '__name:=bad_' + name, '_source:=/tmp/x.mp4',
                                   '_%s:=%s' % (name, value)], capture_output=True, text=True, timeout=60)
            self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
            self.assertIn(name, proc.stdout + proc.stderr)


if __name__ == '__main__':
    rospy.init_node('publisher_people')
    mode = rospy.get_param('~mode')
    case = {'video': PeopleVideoTest, 'topic': PeopleTopicTest}[mode]
    rostest.rosrun('sk_tracking', 'publisher_people_' + mode, case)
