#!/usr/bin/env python3
"""rostest node: images no perception node can use are dropped, logged and counted; no node ends.

Both perception nodes (holistic_publisher.py in ``pub``, operator_publisher.py in ``op``)
and the detector's overlay input read ``/camera/image_raw``. Every image of
:data:`BAD_IMAGES` (width 0, as ``rostopic pub /img sensor_msgs/Image '{encoding:
bgr8}'`` sends it; no encoding; an encoding cv_bridge cannot make bgr8; empty data; a
step that does not match; a side too long; a size too large for its data; an image the
publisher's roi misses) goes out once each node has taken the previous one in. Then:
every node still runs, no traceback in any log, the publisher's perception status on
/diagnostics is WARN and counts the rejected images, and a good image (mono8, rgba8, a
bad frame_id) still gives a Holistic message from each perception node, in the
``frame_id`` parameter's frame when the image's own is not a legal one (issue #26).
"""

import os
import shutil
import sys
import tempfile
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import Image

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from faults_replay_node import Node, detector_args, train_bundle  # noqa: E402
from ros_helpers import messages_taken, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.msg import Holistic  # noqa: E402

TOPIC = '/camera/image_raw'
GOOD_STAMP_S = 4242
PUBLISHER, OPERATOR, DETECTOR = 'bad_images_pub', 'bad_images_op', 'bad_images_detector'


def image(width, height, encoding='bgr8', step=None, data=None, frame_id='camera', stamp_s=1000):
    msg = Image(width=width, height=height, encoding=encoding)
    channels = {'mono8': 1, 'rgba8': 4}.get(encoding, 3)
    msg.step = width * channels if step is None else step
    msg.data = bytes(msg.step * height) if data is None else data
    msg.header.frame_id = frame_id
    msg.header.stamp = rospy.Time(stamp_s)
    return msg


#: (what, message): each refused by every reader.
BAD_IMAGES = [
    ('width 0 (rostopic pub {encoding: bgr8})', Image(encoding='bgr8')),
    ('all zero', Image()),
    ('unsupported encoding', image(8, 8, '16UC1', step=16)),
    ('nonsense encoding', image(8, 8, 'é' * 300, step=24)),
    ('empty data', image(8, 8, data=b'')),
    ('step too short', image(8, 8, step=20)),
    ('step padded', image(8, 8, step=32)),
    ('data one byte short', image(8, 8, data=bytes(8 * 8 * 3 - 1))),
    ('side too long', image(20000, 1, 'mono8')),
    ('size without data', image(4000, 4000, data=b'')),
    ('height 2**31', image(1, 2 ** 31 - 1, 'mono8', data=b'')),
    ('smaller than the roi', image(32, 32)),
]


class Probe:
    """The Holistic messages of one perception node, by stamp."""

    def __init__(self, topic):
        self.lock = threading.Lock()
        self.messages = []
        rospy.Subscriber(topic, Holistic, self._on, queue_size=100)

    def _on(self, msg):
        with self.lock:
            self.messages.append(msg)

    def stamped(self, secs):
        with self.lock:
            return [m for m in self.messages if m.header.stamp.secs == secs]


class BadImagesTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix='sk_bad_images_')
        actions = train_bundle(cls.dir)
        source = ['_source:=topic:' + TOPIC, '_solution:=pose', '_frame_timeout_s:=600']
        cls.nodes = [
            Node('holistic_publisher.py', PUBLISHER, source + ['__ns:=pub', '_roi:=100,100,50,50'], cls.dir),
            Node('operator_publisher.py', OPERATOR, source + ['__ns:=op'], cls.dir),
            Node('detector.py', DETECTOR, detector_args(cls.dir, actions) + ['_image_topic:=' + TOPIC,
                                                                        'H_Topic:=/pub/H_Topic'], cls.dir),
        ]
        cls.pub = rospy.Publisher(TOPIC, Image, queue_size=10)
        cls.holistic = {PUBLISHER: Probe('/pub/H_Topic'), OPERATOR: Probe('/op/H_Topic')}
        cls.statuses = []
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls._on_diagnostics, queue_size=50)
        # The detector draws on an image only while someone watches its overlay.
        rospy.Subscriber('gesture_image', Image, lambda msg: None, queue_size=1)
        for node in cls.nodes:
            node.start()

    @classmethod
    def _on_diagnostics(cls, msg):
        cls.statuses.extend(s for s in msg.status if s.name == 'pub/%s: perception' % PUBLISHER)

    @classmethod
    def tearDownClass(cls):
        for node in cls.nodes:
            node.stop()
        shutil.rmtree(cls.dir, ignore_errors=True)

    def logs(self):
        return '\n'.join('--- %s:\n%s' % (n.name, n.output()[-3000:]) for n in self.nodes)

    def readers(self):
        return ['/pub/' + PUBLISHER, '/op/' + OPERATOR, '/' + DETECTOR]

    def taken(self):
        self.assert_all_up()  # a node that ended says so, with its log, before its stats are asked
        return [messages_taken(node, TOPIC) for node in self.readers()]

    def send_taken(self, msg):
        """Publishes ``msg`` and waits until every reader has taken it in."""
        before = self.taken()
        self.pub.publish(msg)
        wait_for(self.taken,
                 lambda now: all(n > b for n, b in zip(now, before)),
                 what='every reader to take in the next image (had %s)' % before)

    def assert_all_up(self):
        for node in self.nodes:
            self.assertTrue(node.alive(), '%s ended:\n%s' % (node.name, self.logs()))
            self.assertNotIn('Traceback', node.output(), self.logs())

    def test_unusable_images_are_dropped_counted_and_the_nodes_answer_good_ones(self):
        wait_for_connections(self.pub, n=3, timeout_s=90)
        # A first good image: the detector draws its overlay only once it has landmarks.
        self.send_taken(image(320, 240, stamp_s=GOOD_STAMP_S - 1))
        wait_for(lambda: self.holistic[PUBLISHER].stamped(GOOD_STAMP_S - 1), what='the first Holistic message')
        for what, msg in BAD_IMAGES:
            self.send_taken(msg)
            self.assert_all_up()
        status = wait_for(lambda: self.statuses[-1] if self.statuses else None,
                          lambda s: s is not None and s.level == 1 and
                          int(dict((v.key, v.value) for v in s.values).get('rejected_images', 0)) >= len(BAD_IMAGES),
                          what='a WARN perception status counting %d rejected images' % len(BAD_IMAGES))
        self.assertIn('dropping unusable images', status.message)
        for name in (PUBLISHER, OPERATOR):
            self.assertIn('dropping image from', self.nodes[[n.name for n in self.nodes].index(name)].output())

        # Good images of other encodings (and a frame_id TF refuses) are used.
        for i, (encoding, frame_id) in enumerate([('mono8', 'camera'), ('rgba8', 'bad frame'), ('bgr8', '/cam')]):
            self.send_taken(image(320, 240, encoding, frame_id=frame_id, stamp_s=GOOD_STAMP_S + i))
            for name, probe in self.holistic.items():
                try:
                    got = wait_for(lambda: probe.stamped(GOOD_STAMP_S + i), what='%s to answer a good %s image'
                                   % (name, encoding))
                except AssertionError as exc:
                    raise AssertionError('%s\n%s' % (exc, self.logs())) from None
                self.assertEqual(got[0].header.frame_id, 'camera')
        self.assert_all_up()


if __name__ == '__main__':
    rospy.init_node('perception_bad_images')
    rostest.rosrun('sk_tracking', 'perception_bad_images', BadImagesTest)
