#!/usr/bin/env python3
"""rostest node: the publisher fed by a sensor_msgs/CompressedImage topic (issue #24 item 2).

``test_compressed_images_drive_the_chain_to_a_gesture``: the holistic publisher starts on
``topic:/wifi_camera/image_raw/compressed`` before anything advertises it (it says so and
reads it as an Image meanwhile); then the test advertises it as CompressedImage and the
publisher subscribes as such. A real photo (the registry's astronaut, as JPEG bytes) goes
through the publisher (pose) and the detector (the fault tests' trained GO/STOP bundle) to
a Holistic message with the pose, in the image's size and frame, and a Gesture with a
class. Malformed compressed messages (not an image, empty, a depth image, a format naming
another codec, a PNG header declaring 60000 x 60000 pixels, a JPEG wider than any camera)
are dropped, logged and counted (WARN, ``rejected_images`` on /diagnostics), the node runs
on without a traceback and answers the next good image. The annotated image is offered
on ``annotated_image/compressed`` (CompressedImage) and a subscriber there gets JPEGs of
the frame's size; so does one of the detector's ``gesture_image/compressed``.

``test_compressed_prefix_forces_the_type_and_a_wrong_type_is_refused``: ``compressed:NAME``
subscribes as CompressedImage at once, though nothing advertises NAME; a topic the master
already lists as CompressedImage is read as such from the start (no "not advertised"
line); a topic of another type (std_msgs/String) ends the publisher with exit 1 and one
line naming the topic and its type.
"""

import os
import shutil
import sys
import tempfile
import threading
import unittest
import xmlrpc.client

import cv2
import numpy as np
import rosgraph
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import CompressedImage, Image
from std_msgs.msg import String

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from faults_replay_node import Node, detector_args, train_bundle  # noqa: E402
from media import REGISTRY_MEDIA  # noqa: E402
from ros_helpers import DEADLINE_S, messages_taken, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.msg import Gesture, Holistic  # noqa: E402

CAMERA = '/wifi_camera/image_raw/compressed'
FRAME_ID = 'wifi_camera'
PUBLISHER, DETECTOR = 'compressed_pub', 'compressed_detector'
#: The publisher's MediaPipe start and a busy machine: generous.
START_S = 90.0
GOOD_STAMP_S = 5000


def jpeg_of(image):
    return cv2.imencode('.jpg', image, [int(cv2.IMWRITE_JPEG_QUALITY), 90])[1].tobytes()


def compressed(fmt, data, stamp_s=1000):
    msg = CompressedImage(format=fmt, data=data)
    msg.header.frame_id = FRAME_ID
    msg.header.stamp = rospy.Time(stamp_s)
    return msg


def bad_messages(photo_jpeg, photo_png):
    bomb = photo_png[:16] + (60000).to_bytes(4, 'big') + (60000).to_bytes(4, 'big') + photo_png[24:]
    too_wide = jpeg_of(np.zeros((1, 9000, 3), np.uint8))
    return [
        ('not an image', compressed('jpeg', b'hello' * 100)),
        ('empty', compressed('jpeg', b'')),
        ('a depth image', compressed('16UC1; compressedDepth png', photo_png)),
        ('a format naming another codec', compressed('bmp', photo_jpeg)),
        ('png said, jpeg sent', compressed('png', photo_jpeg)),
        ('a PNG declaring 60000x60000', compressed('png', bomb)),
        ('a JPEG 9000 pixels wide', compressed('jpeg', too_wide)),
        ('zeros after a PNG header', compressed('png', photo_png[:33] + bytes(2000))),
    ]


def subscribed_type(node, topic):
    """The type ``node`` subscribes ``topic`` with (its own XML-RPC getSubscriptions), or None."""
    uri = rosgraph.Master(rospy.get_name()).lookupNode(node)
    code, status, subscriptions = xmlrpc.client.ServerProxy(uri).getSubscriptions(rospy.get_name())
    if code != 1:
        raise AssertionError('getSubscriptions of %s failed: %s' % (node, status))
    return dict(subscriptions).get(topic)


def inbound_connections(node, topic):
    """How many publishers of ``topic`` ``node`` is connected to (its XML-RPC getBusInfo)."""
    uri = rosgraph.Master(rospy.get_name()).lookupNode(node)
    code, status, info = xmlrpc.client.ServerProxy(uri).getBusInfo(rospy.get_name())
    if code != 1:
        raise AssertionError('getBusInfo of %s failed: %s' % (node, status))
    return sum(1 for conn in info if conn[2] == 'i' and conn[4] == topic)


def advertised_type(topic):
    return dict(rosgraph.Master(rospy.get_name()).getTopicTypes()).get(topic)


class Keep:
    """Every message of a topic, kept."""

    def __init__(self, topic, cls):
        self.lock = threading.Lock()
        self.messages = []
        self.sub = rospy.Subscriber(topic, cls, self._on, queue_size=100)

    def _on(self, msg):
        with self.lock:
            self.messages.append(msg)

    def stamped(self, secs):
        with self.lock:
            return [m for m in self.messages if m.header.stamp.secs == secs]

    def all(self):
        with self.lock:
            return list(self.messages)


class CompressedInputTest(unittest.TestCase):

    def setUp(self):
        self.photo = cv2.imread(os.path.join(REGISTRY_MEDIA, 'astronaut.png'))
        self.assertIsNotNone(self.photo, 'astronaut.png missing from %s: run make setup' % REGISTRY_MEDIA)
        self.dir = tempfile.mkdtemp(prefix='sk_compressed_')
        self.nodes = []

    def tearDown(self):
        for node in self.nodes:
            node.stop()
        shutil.rmtree(self.dir, ignore_errors=True)

    def start(self, script, name, args):
        node = Node(script, name, args, self.dir).start()
        self.nodes.append(node)
        return node

    def logs(self):
        return '\n'.join('--- %s:\n%s' % (n.name, n.output()[-3000:]) for n in self.nodes)

    def wait_output(self, node, text, timeout_s=START_S):
        try:
            wait_for(lambda: (node.alive(), text in node.output()), lambda got: got[1] or not got[0], timeout_s,
                     '%s to log "%s"' % (node.name, text))
        except AssertionError as exc:
            raise AssertionError('%s\n%s' % (exc, self.logs())) from None
        self.assertIn(text, node.output(), '%s ended:\n%s' % (node.name, self.logs()))

    def send_taken(self, pub, msg, node='/' + PUBLISHER):
        """Publishes ``msg`` and waits until ``node`` has taken it in."""
        before = messages_taken(node, pub.resolved_name)
        pub.publish(msg)
        wait_for(lambda: messages_taken(node, pub.resolved_name), lambda n: n > before, DEADLINE_S,
                 '%s to take in the next message on %s (had %d)' % (node, pub.resolved_name, before))

    def answer(self, probe, stamp_s, what):
        try:
            return wait_for(lambda: probe.stamped(stamp_s), timeout_s=START_S, what=what)[0]
        except AssertionError as exc:
            raise AssertionError('%s\n%s' % (exc, self.logs())) from None

    def test_compressed_images_drive_the_chain_to_a_gesture(self):
        actions = train_bundle(self.dir)
        publisher = self.start('holistic_publisher.py', PUBLISHER, [
            '_source:=topic:' + CAMERA, '_solution:=pose', '_frame_timeout_s:=600', '_topic:=/H_Topic'])
        detector = self.start('detector.py', DETECTOR, detector_args(self.dir, actions) + [
            '_image_topic:=/plain_camera/image_raw'])
        holistic, gestures = Keep('/H_Topic', Holistic), Keep('/gesture', Gesture)
        statuses = Keep('/diagnostics', DiagnosticArray)

        # Nothing advertises the camera yet: the publisher says so and reads it as an Image.
        self.wait_output(publisher, 'is not advertised yet')  # logged just before it subscribes
        wait_for(lambda: subscribed_type('/' + PUBLISHER, CAMERA), lambda t: t is not None, START_S,
                 'the publisher to subscribe %s' % CAMERA)
        self.assertEqual(subscribed_type('/' + PUBLISHER, CAMERA), 'sensor_msgs/Image')
        camera = rospy.Publisher(CAMERA, CompressedImage, queue_size=10)
        self.wait_output(publisher, 'is advertised as sensor_msgs/CompressedImage')
        wait_for(lambda: subscribed_type('/' + PUBLISHER, CAMERA), lambda t: t == 'sensor_msgs/CompressedImage',
                 what='the publisher to subscribe %s as a CompressedImage' % CAMERA)
        wait_for_connections(camera, timeout_s=START_S)
        self.wait_output(detector, 'detector: model')
        wait_for(lambda: inbound_connections('/' + DETECTOR, '/H_Topic'), timeout_s=START_S,
                 what='the detector connected to the publisher on /H_Topic')

        # A real photo, compressed, to a pose and a gesture in the image's frame.
        photo_jpeg = jpeg_of(self.photo)
        self.send_taken(camera, compressed('bgr8; jpeg compressed bgr8', photo_jpeg, GOOD_STAMP_S))
        got = self.answer(holistic, GOOD_STAMP_S, 'a Holistic message for the compressed photo')
        self.assertEqual(list(got.present), [True], 'no pose found in the compressed photo')
        self.assertEqual((got.width, got.height), (self.photo.shape[1], self.photo.shape[0]))
        self.assertEqual(got.header.frame_id, FRAME_ID)
        gesture = self.answer(gestures, GOOD_STAMP_S, 'a Gesture for the compressed photo')
        self.assertIn(gesture.name, ('GO', 'STOP'))
        self.assertEqual(gesture.header.frame_id, FRAME_ID)
        print('compressed photo: %d JPEG bytes (%dx%d), gesture %s p=%.2f'
              % (len(photo_jpeg), got.width, got.height, gesture.name, gesture.probability))

        # The annotated image, compressed, to a subscriber of <topic>/compressed.
        self.assertEqual(advertised_type('/annotated_image/compressed'), 'sensor_msgs/CompressedImage')
        annotated = Keep('/annotated_image/compressed', CompressedImage)
        wait_for_connections(annotated.sub, timeout_s=START_S)
        self.send_taken(camera, compressed('jpeg', photo_jpeg, GOOD_STAMP_S + 1))
        out = self.answer(annotated, GOOD_STAMP_S + 1, 'an annotated image on annotated_image/compressed')
        self.assertIn('jpeg', out.format)
        image = cv2.imdecode(np.frombuffer(out.data, np.uint8), cv2.IMREAD_COLOR)
        self.assertEqual(image.shape, self.photo.shape)
        print('annotated_image/compressed: %d bytes for %dx%d (raw bgr8: %d bytes)'
              % (len(out.data), image.shape[1], image.shape[0], image.size))

        # The detector's overlay, compressed, once it has landmarks.
        overlay = Keep('/gesture_image/compressed', CompressedImage)
        plain = rospy.Publisher('/plain_camera/image_raw', Image, queue_size=1)
        wait_for_connections(overlay.sub, timeout_s=START_S)
        wait_for_connections(plain, timeout_s=START_S)
        raw = Image(height=self.photo.shape[0], width=self.photo.shape[1], encoding='bgr8',
                    step=self.photo.shape[1] * 3, data=self.photo.tobytes())
        raw.header.stamp = rospy.Time(GOOD_STAMP_S + 2)
        self.send_taken(plain, raw, '/' + DETECTOR)
        out = self.answer(overlay, GOOD_STAMP_S + 2, 'the overlay on gesture_image/compressed')
        self.assertEqual(cv2.imdecode(np.frombuffer(out.data, np.uint8), cv2.IMREAD_COLOR).shape, self.photo.shape)

        # Malformed compressed messages: dropped, counted; the node answers the next good one.
        bad = bad_messages(photo_jpeg, cv2.imencode('.png', self.photo)[1].tobytes())
        for what, msg in bad:
            self.send_taken(camera, msg)
            self.assertTrue(publisher.alive(), 'the publisher ended on %s:\n%s' % (what, self.logs()))
        name = '%s: perception' % PUBLISHER  # ros.diagnostics.status_name: no leading slash

        def last_status():
            found = [s for array in statuses.all() for s in array.status if s.name == name]
            return found[-1] if found else None
        status = wait_for(last_status, lambda s: s is not None and s.level == 1 and int(
            dict((v.key, v.value) for v in s.values).get('rejected_images', 0)) >= len(bad),
            what='a WARN perception status counting %d rejected images' % len(bad))
        self.assertIn('dropping unusable images', status.message)
        self.assertIn('dropping image from image topic %s' % CAMERA, publisher.output())
        self.send_taken(camera, compressed('png', cv2.imencode('.png', self.photo)[1].tobytes(), GOOD_STAMP_S + 3))
        got = self.answer(holistic, GOOD_STAMP_S + 3, 'a Holistic message for a good PNG after the bad ones')
        self.assertEqual(list(got.present), [True])
        for node in self.nodes:
            self.assertTrue(node.alive(), '%s ended:\n%s' % (node.name, self.logs()))
            self.assertNotIn('Traceback', node.output(), self.logs())
        self.assertTrue(detector.alive())

    def test_compressed_prefix_forces_the_type_and_a_wrong_type_is_refused(self):
        early_topic, forced_topic, words_topic = '/early/compressed', '/not_advertised/compressed', '/words'
        early_camera = rospy.Publisher(early_topic, CompressedImage, queue_size=1)
        words = rospy.Publisher(words_topic, String, queue_size=1)
        wait_for(lambda: (advertised_type(early_topic), advertised_type(words_topic)),
                 lambda got: all(got), what='the test topics on the master')
        common = ['_solution:=pose', '_frame_timeout_s:=600']
        wrong = self.start('holistic_publisher.py', 'wrong_type', ['_source:=topic:' + words_topic] + common
                           + ['__ns:=wrong'])
        forced = self.start('holistic_publisher.py', 'forced', ['_source:=compressed:' + forced_topic] + common
                            + ['__ns:=forced'])
        early = self.start('holistic_publisher.py', 'early', ['_source:=topic:' + early_topic] + common
                           + ['__ns:=early'])

        try:
            code = wrong.proc.wait(START_S)
        except Exception:
            self.fail('a publisher on a std_msgs/String topic did not end:\n%s' % self.logs())
        self.assertEqual(code, 1, self.logs())
        fatal = [line for line in wrong.output().splitlines() if 'FATAL' in line]
        self.assertEqual(len(fatal), 1, wrong.output())
        self.assertIn('image topic /words is advertised as std_msgs/String', fatal[0])
        self.assertNotIn('Traceback', wrong.output())

        for node, topic in ((forced, forced_topic), (early, early_topic)):
            self.wait_output(node, 'MediaPipe warmed up')  # its source is open: subscribed
            self.assertEqual(subscribed_type('/%s/%s' % (node.name, node.name), topic), 'sensor_msgs/CompressedImage',
                             self.logs())
            self.assertNotIn('not advertised yet', node.output())
        holistic = Keep('/early/H_Topic', Holistic)
        wait_for_connections(early_camera, timeout_s=START_S)
        msg = compressed('jpeg', jpeg_of(self.photo), GOOD_STAMP_S)
        self.send_taken(early_camera, msg, '/early/early')
        self.assertEqual(list(self.answer(holistic, GOOD_STAMP_S, 'early to answer a compressed photo').present),
                         [True])
        for node in (forced, early):
            self.assertTrue(node.alive(), self.logs())
            self.assertNotIn('Traceback', node.output(), self.logs())


if __name__ == '__main__':
    rospy.init_node('compressed_input')
    rostest.rosrun('sk_tracking', 'compressed_input', CompressedInputTest)
