#!/usr/bin/env python3
"""Checks which camera model the skeleton is placed with (camera_info_topic.test, camera_model_video.test)."""

import os
import subprocess
import sys
import unittest

import cv2
import numpy as np
import rospy
import rostest
from cv_bridge import CvBridge
from sensor_msgs.msg import CameraInfo, Image
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from ros_helpers import Collector, RosoutLog, publish_taken, wait_for, wait_for_connections
from sk_tracking.msg import Holistic

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                      'scripts', 'holistic_publisher.py')
#: The person's distance in the demo's video, metres.
NEAR_M, FAR_M = 5.0, 7.0


def same_stamp(a, b):
    return abs((a - b).to_sec()) < 1e-4


def body_x(tf_messages, child, stamp=None):
    """Forward distances (TF x, frame ``camera``: REP 103 body axes) of ``child``, at ``stamp`` if given."""
    return [t.transform.translation.x for msg in tf_messages for t in msg.transforms
            if t.child_frame_id == child and (stamp is None or same_stamp(t.header.stamp, stamp))]


def camera_info(width, height, f, frame_id='camera'):
    msg = CameraInfo(width=width, height=height, distortion_model='plumb_bob')
    msg.header.frame_id = frame_id
    msg.D = [0.0] * 5
    msg.K = [f, 0.0, width / 2.0, 0.0, f, height / 2.0, 0.0, 0.0, 1.0]
    msg.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.P = [f, 0.0, width / 2.0, 0.0, 0.0, f, height / 2.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    return msg


class CameraInfoTopicTest(unittest.TestCase):
    """A CameraInfo beside a ``topic:`` source is the skeleton's camera model."""

    ns = '/cam/'
    node = '/cam/mediapipe'

    def setUp(self):
        self.bridge = CvBridge()
        self.log = RosoutLog()
        self.holistic = Collector(self.ns + 'H_Topic', Holistic)
        self.markers = Collector(self.ns + 'skeleton', MarkerArray)
        self.tf_messages = Collector('/tf', TFMessage)
        self.image_pub = rospy.Publisher(self.ns + 'image_raw', Image, queue_size=1)
        self.info_pub = rospy.Publisher(self.ns + 'camera_info', CameraInfo, queue_size=1)
        wait_for_connections(self.image_pub)
        wait_for_connections(self.info_pub)
        wait_for_connections(self.markers.sub)
        self.log.wait_connected(self.node)

    def exchange(self, bgr):
        """Sends one image and returns its Holistic message (one image at a time: none is dropped)."""
        msg = self.bridge.cv2_to_imgmsg(bgr, encoding='bgr8')
        msg.header.frame_id = 'camera'
        msg.header.stamp = rospy.Time.now()
        publish_taken(self.image_pub, msg, self.node)
        stamp = msg.header.stamp
        return wait_for(lambda: [m for m in self.holistic.messages() if same_stamp(m.header.stamp, stamp)], bool,
                        what='the Holistic message of the image sent at %s' % stamp)[0]

    def placed_x(self, bgr):
        """Sends one image; the TF x of body_cam1 at its stamp, or None when it does not come (a retry)."""
        stamp = self.exchange(bgr).header.stamp
        try:
            return wait_for(lambda: body_x(self.tf_messages.messages(), 'body_cam1', stamp), bool, timeout_s=10,
                            what='TF body_cam1 at %s' % stamp)[0]
        except AssertionError:
            return None

    def depth_with(self, photo, until, what):
        return wait_for(lambda: self.placed_x(photo), lambda x: x is not None and until(x), timeout_s=90,
                        what=what)

    def test_camera_info_beside_the_image_topic_is_used(self):
        # The demo video's first frame: a person about 6 m away (far enough that distance goes with 1/f).
        capture = cv2.VideoCapture(rospy.get_param('~video'))
        ok, photo = capture.read()
        capture.release()
        self.assertTrue(ok, 'no frame in %s' % rospy.get_param('~video'))
        height, width = photo.shape[:2]
        f60 = (width / 2.0) / np.tan(np.radians(30.0))

        # No CameraInfo yet: 60 degrees across the image.
        by_fov = self.depth_with(photo, lambda x: x > 1.0, 'the frame placed with the field of view')
        rospy.loginfo('field of view: %.3f m', by_fov)
        # The node crops (roi 350,0,650,500): 60 degrees are the full image's, not the crop's.
        self.assertTrue(NEAR_M < by_fov < FAR_M, by_fov)

        # A calibration of twice that focal length: the same picture, twice as far.
        mark = self.log.mark(self.node)
        self.info_pub.publish(camera_info(width, height, 2 * f60))
        self.log.wait_for_line(self.node, 'camera model %dx%d fx %.1f' % (width, height, 2 * f60), after=mark)
        calibrated = self.depth_with(photo, lambda x: abs(x / by_fov - 2.0) < 0.06, 'twice the distance')
        rospy.loginfo('CameraInfo with fx %.1f: %.3f m', 2 * f60, calibrated)

        # The same calibration at twice the resolution, binned 2x2 by the driver: the same model.
        binned = camera_info(2 * width, 2 * height, 4 * f60)
        binned.binning_x = binned.binning_y = 2
        mark = self.log.mark(self.node)
        self.info_pub.publish(binned)
        self.info_pub.publish(camera_info(width, height, float('nan')))          # malformed: dropped
        self.log.wait_for_line(self.node, 'dropping CameraInfo from /cam/camera_info', after=mark)
        again = self.depth_with(photo, lambda x: True, 'the photo after a malformed CameraInfo')
        self.assertAlmostEqual(again / by_fov, 2.0, delta=0.06)

        # A calibration of another aspect ratio describes other images: nobody is placed
        # (the markers are deleted, no TF), and the landmarks still go out.
        mark = self.log.mark(self.node)
        self.info_pub.publish(camera_info(width * 2, height, 2 * f60))
        self.log.wait_for_line(self.node, 'camera model %dx%d' % (width * 2, height), after=mark)

        since = self.exchange(photo).header.stamp

        def deletes():
            return [m for a in self.markers.messages() for m in a.markers
                    if m.ns == 'body_cam1' and m.action == Marker.DELETE and m.header.stamp >= since]
        # The first frame placed with it deletes the person's markers: found, not placed.
        stamp = wait_for(lambda: (self.exchange(photo), deletes())[1], bool, timeout_s=60,
                         what='the DELETE of body_cam1 after the CameraInfo of another aspect ratio')[0].header.stamp
        self.log.wait_for_line(self.node, 'another aspect ratio', after=mark)
        frame = [m for m in self.holistic.messages() if same_stamp(m.header.stamp, stamp)]
        self.assertTrue(frame and frame[0].present[0], 'the deleted frame had no pose: %s' % frame)
        self.exchange(photo)  # one more round trip: a TF of the deleted frame would be in by now
        self.assertEqual(body_x(self.tf_messages.messages(), 'body_cam1', stamp), [], 'TF of a person not placed')

        # Back to a fitting calibration: placed again.
        self.info_pub.publish(camera_info(width, height, f60))
        self.depth_with(photo, lambda x: abs(x / by_fov - 1.0) < 0.05, 'the field of view distance again')

    def test_a_bad_calibration_file_exits_2_naming_the_parameter(self):
        for value in ('/nonexistent/camera.yaml', 'package://sk_tracking/camera.yaml'):
            proc = subprocess.run([sys.executable, SCRIPT, '__name:=bad_calibration', '_source:=/tmp/x.mp4',
                                   '_camera_info_url:=' + value], capture_output=True, text=True, timeout=60)
            out = proc.stdout + proc.stderr
            self.assertEqual(proc.returncode, 2, out)
            self.assertIn('parameter camera_info_url', out)
            self.assertNotIn('Traceback', out)


class CameraModelVideoTest(unittest.TestCase):
    """make demo's performance (the video cropped to the person): the TF body_<id> distance."""

    def test_the_cropped_video_places_the_person_5_to_7_m_away(self):
        tf_messages = Collector('/tf', TFMessage)
        # The camera model each skeleton was placed with, beside the annotated image (a subscriber
        # to the CameraInfo alone is enough to have it drawn and sent).
        infos = {ns: Collector('/%s/camera_info' % ns, CameraInfo) for ns in ('demo', 'calib')}
        ended = {}
        for ns in ('demo', 'calib'):
            ended[ns] = Collector('/%s/skeleton' % ns, MarkerArray)
        for ns, collector in ended.items():
            collector.wait_for(lambda got: any(m.action == Marker.DELETEALL for a in got for m in a.markers),
                               'the end of the %s performance (DELETEALL)' % ns, timeout_s=180)
        # The crop of the full picture (roi 350,0,650,500): the full image's focal length, cx moved by 350.
        f60 = 884.0 / np.tan(np.radians(30.0))
        for ns, (fx, cx, cy) in (('demo', (f60, 884.0 - 350, 497.0)), ('calib', (1600.0, 884.0 - 350, 497.0))):
            info = infos[ns].wait_for(bool, 'a CameraInfo beside /%s/annotated_image' % ns)[0]
            self.assertEqual((info.width, info.height), (650, 500))
            np.testing.assert_allclose(info.K, [fx, 0, cx, 0, fx, cy, 0, 0, 1], atol=0.01)
            self.assertEqual(info.header.frame_id, 'camera')
        demo = np.array(body_x(tf_messages.messages(), 'body_demo1'))
        calib = np.array(body_x(tf_messages.messages(), 'body_calib1'))
        rospy.loginfo('TF x: demo median %.2f m (%d), calibration median %.2f m (%d)',
                      np.median(demo), len(demo), np.median(calib), len(calib))
        self.assertGreater(len(demo), 50)
        self.assertGreater(len(calib), 50)
        self.assertTrue(NEAR_M < np.median(demo) < FAR_M, np.median(demo))
        self.assertTrue(NEAR_M < np.median(calib) < FAR_M, np.median(calib))
        # The calibration's focal length (800 px at 884 px wide) against 60 degrees' (765.6 px).
        self.assertAlmostEqual(np.median(calib) / np.median(demo), 800.0 / (442.0 / np.tan(np.radians(30.0))),
                               delta=0.03)


if __name__ == '__main__':
    rospy.init_node('camera_model_test')
    mode = rospy.get_param('~mode')
    case = {'topic': CameraInfoTopicTest, 'video': CameraModelVideoTest}[mode]
    rostest.rosrun('sk_tracking', {'topic': 'camera_info_topic', 'video': 'camera_model_video'}[mode], case)
