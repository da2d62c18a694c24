#!/usr/bin/env python3
"""The pose classifier node: Holistic landmarks on ``H_Topic`` in, ``Gesture`` on ``gesture`` out.

Every frame is classified with a trained model bundle (``sk_tracking.learning.detector``):
per-class thresholds, N-frame smoothing, and the mapped action from the ``actions``
YAML. A frame missing a part the model needs publishes an empty name. With
``image_topic`` set, the report's CLASS/PROB box is drawn beside the person's left ear
on each incoming image and published on ``gesture_image`` (and as JPEG on
``gesture_image/compressed``) while someone subscribes.
Malformed messages are logged (throttled) and dropped; a bad parameter ends the node
with exit code 2. ``threshold`` and ``smoothing_frames`` can be changed while it runs
(dynamic_reconfigure in ``~``); rates, the last message's age and the last gesture go out
on /diagnostics (WARN after ``input_timeout_s`` without landmarks). ``queue_size`` is
H_Topic's subscriber queue: 1 live (the newest frame wins), 100 under use_sim_time (a
replay such as ``rosbag play --clock``: every frame classified), at most 1000.
"""

import threading

import rospy
from sensor_msgs.msg import Image

from sk_tracking.core.actions import check_mapped_classes
from sk_tracking.core.health import EventRate
from sk_tracking.learning.bundle import LayoutMismatchError, version_warnings
from sk_tracking.learning.detector_config import build_detector, detector_config
from sk_tracking.learning.detector_health import detector_status
from sk_tracking.msg import Gesture, Holistic
from sk_tracking.perception.drawing import draw_overlay
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.diagnostics import Diagnostics
from sk_tracking.ros.image_source import TopicImageError, to_bgr
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.ros.perception_node import AnnotatedImagePublisher
from sk_tracking.ros.reconfigure import ReconfigureServer

TOPIC = 'H_Topic'
GESTURE_TOPIC = 'gesture'
OVERLAY_TOPIC = 'gesture_image'


class DetectorNode:
    """Wires a library Detector to the topics; the lock guards the detector and the last frame."""

    def __init__(self, config, detector):
        self.detector = detector
        self.source = config.source or detector.bundle.name
        self.reader = HolisticReader()
        self.lock = threading.Lock()
        self.last = None  # (result, landmarks) of the newest frame, for the overlay
        self.inputs, self.outputs, self.dropped = EventRate(), EventRate(), 0
        self.pub = rospy.Publisher(GESTURE_TOPIC, Gesture, queue_size=10)
        self.overlay_pub = None
        if config.image_topic:
            from cv_bridge import CvBridge
            self.bridge = CvBridge()
            self.overlay_pub = AnnotatedImagePublisher(OVERLAY_TOPIC)
            rospy.Subscriber(config.image_topic, Image, self._on_image, queue_size=1, buff_size=2 ** 24)
        self.reconfigure = ReconfigureServer(detector.tunables(), lambda values: detector.tune(**values),
                                             lambda: {t.name: t.value for t in detector.tunables()},
                                             lock=self.lock, what='detector')
        self.diagnostics = Diagnostics([('gesture detection', lambda: detector_status(
            detector, self.inputs, self.outputs, self.dropped, self.last and self.last[0], config.input_timeout_s))],
            hardware_id=rospy.resolve_name(TOPIC))
        # One message per frame; in a replay (use_sim_time) a queue long enough to keep
        # every frame of a bag played with rosbag play (config.queue_size).
        rospy.Subscriber(TOPIC, Holistic, self._on_holistic, queue_size=config.queue_size)
        bundle = detector.bundle
        rospy.loginfo('detector: model %s (%s, accuracy %s) on %s, classes %s, required parts %s, '
                      'smoothing %d frames, queue %d', bundle.path, bundle.metrics.get('algorithm'),
                      bundle.metrics.get('accuracy'), bundle.layout.describe(), ', '.join(bundle.classes),
                      ','.join(detector.required_parts) or 'none', detector.smoother.frames, config.queue_size)
        for warning in version_warnings(bundle):
            rospy.logwarn('detector: %s', warning)

    def _on_holistic(self, msg):
        self.inputs.tick()
        got = self.reader.read_or_warn(msg, TOPIC)
        if got is None:
            self.dropped += 1
            return
        layout, landmarks = got
        with self.lock:
            try:
                result = self.detector.update(layout, landmarks)
            except LayoutMismatchError as exc:
                self.dropped += 1
                rospy.logerr_throttle(5.0, 'dropping Holistic message: %s' % exc)
                return
            self.last = (result, landmarks)
        out = Gesture()
        out.header = msg.header
        out.name = result.name
        out.probability = result.probability
        out.action = result.action
        out.source = self.source
        self.pub.publish(out)
        self.outputs.tick()

    def _on_image(self, msg):
        if not self.overlay_pub.wanted:
            return
        with self.lock:
            last = self.last
        if last is None:
            return
        try:
            image = to_bgr(self.bridge, msg)
        except TopicImageError as exc:
            rospy.logwarn_throttle(5.0, 'dropping image on the overlay input: %s' % exc)
            return
        draw_overlay(image, last[0], last[1])
        self.overlay_pub.publish(image, msg.header)


def main():
    init_node('detector')
    sim_time = bool(rospy.get_param('/use_sim_time', False))
    config = build_or_exit(lambda: detector_config(private_lookup, sim_time=sim_time))
    detector = build_or_exit(lambda: build_detector(config))
    # A map key the model cannot output is a typo that would silently map nothing.
    build_or_exit(lambda: check_mapped_classes(detector.action_map, detector.bundle.classes))
    DetectorNode(config, detector)
    rospy.spin()


if __name__ == '__main__':
    main()
