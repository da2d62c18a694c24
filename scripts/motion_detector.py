#!/usr/bin/env python3
"""The motion gesture node: Holistic landmarks on ``H_Topic`` in, ``Gesture`` on ``gesture`` out.

One hand (parameter ``hand``) is followed through a sliding window; a trained motion
bundle (``python -m sk_tracking train-motion``) classifies every window and the firing
rule of ``sk_tracking.motion.MotionTrigger`` publishes one Gesture per performed motion
(name, probability, the action from the ``actions`` YAML). Frames without the hand
publish an empty Gesture (name "") so that robot control stops; other frames publish
nothing. Malformed messages are logged (throttled) and dropped; a bad parameter ends
the node with exit code 2.
"""

import threading

import rospy

from sk_tracking.core.actions import check_mapped_classes
from sk_tracking.learning.bundle import version_warnings
from sk_tracking.motion import build_recogniser, motion_config, pick_hand
from sk_tracking.msg import Gesture, Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup

TOPIC = 'H_Topic'
GESTURE_TOPIC = 'gesture'


class MotionDetectorNode:
    """Wires a library MotionRecogniser to the topics; the lock guards the recogniser."""

    def __init__(self, config, bundle, recogniser):
        self.config = config
        self.recogniser = recogniser
        self.source = config.source or bundle.name
        self.reader = HolisticReader()
        self.lock = threading.Lock()
        self.pub = rospy.Publisher(GESTURE_TOPIC, Gesture, queue_size=10)
        rospy.Subscriber(TOPIC, Holistic, self._on_holistic, queue_size=10)
        rospy.loginfo('motion_detector: model %s (%s, accuracy %s), classes %s, window %.2f s / %d frames, '
                      'hand %s, threshold %.2f', bundle.path, bundle.metrics.get('algorithm'),
                      bundle.metrics.get('accuracy'), ', '.join(bundle.classes), recogniser.window.window_s,
                      recogniser.window.n_frames, config.hand, config.threshold)
        for warning in version_warnings(bundle):
            rospy.logwarn('motion_detector: %s', warning)

    def _on_holistic(self, msg):
        got = self.reader.read_or_warn(msg, TOPIC)
        if got is None:
            return
        _, landmarks = got
        stamp_s = msg.header.stamp.to_sec() or rospy.get_time()
        with self.lock:
            result = self.recogniser.update(stamp_s, pick_hand(landmarks, self.config.hand))
        if result.hand_seen and not result.name:
            return
        out = Gesture()
        out.header = msg.header
        out.name = result.name
        out.probability = result.probability
        out.action = result.action
        out.source = self.source
        self.pub.publish(out)
        if result.name:
            rospy.loginfo('motion_detector: %s (%.2f) -> %s', result.name, result.probability,
                          result.action or 'no action')


def main():
    init_node('motion_detector')
    config = build_or_exit(lambda: motion_config(private_lookup))
    bundle, recogniser = build_or_exit(lambda: build_recogniser(config))
    # A map key the model cannot output is a typo that would silently map nothing.
    build_or_exit(lambda: check_mapped_classes(recogniser.action_map, bundle.classes))
    MotionDetectorNode(config, bundle, recogniser)
    rospy.spin()


if __name__ == '__main__':
    main()
