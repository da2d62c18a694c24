#!/usr/bin/env python3
"""Publishes the *operator's* landmarks on ``H_Topic``; every tracked person on ``humans/bodies/tracked``.

Like holistic_publisher.py (same source, solution and part parameters, same Holistic
messages), but it tracks every person in view (sk_tracking.people.finder) and only the person
who claimed control with the claim gesture (sk_tracking.people.arbiter) reaches ``H_Topic``;
``operator_id`` says who. While nobody holds control every message is "nobody" (all
parts absent), so the detector sends no gesture and robot control keeps the robot
stopped. Control changes are logged and published, latched, on ``operator``
(std_msgs/String, "" = nobody). The operator is shown in RViz as in holistic_publisher.py:
skeleton markers on ``skeleton`` and the TF frame ``body_<track id>`` (body_b1, ...), while
they hold control and are found (only their landmarks are computed). Messages carry an
image topic's own frame_id. Parameters: see launch/operator.launch. A bad parameter ends
the node with exit code 2, a source that does not open with 1.
"""

import sys

import rospy
from std_msgs.msg import String

from sk_tracking.core.params import ParameterError
from sk_tracking.msg import TrackedPeople, TrackedPerson
from sk_tracking.people.arbiter import operator_config
from sk_tracking.people.operator_tracking import build_operator_tracker, draw_people
from sk_tracking.perception.drawing import draw_landmarks, draw_text_box
from sk_tracking.perception.pipeline import LandmarkPipeline
from sk_tracking.perception.publisher_config import GLOBAL_PARAMETERS, publisher_config
from sk_tracking.perception.skeleton import skeleton_config
from sk_tracking.perception.sources import SourceError
from sk_tracking.ros.params import build_or_exit, lookup_with_globals
from sk_tracking.ros.perception_node import AnnotatedImagePublisher, HolisticOutputs, open_configured_source


def configs(lookup_fn):
    """Both configurations; the operator publisher needs pose landmarks for its gestures."""
    config = publisher_config(lookup_fn)
    if 'pose' not in config.parts:
        raise ParameterError('parameter parts (or solution): the operator publisher needs pose '
                             'landmarks for the claim and release gestures; got %s' % ','.join(config.parts))
    return config, operator_config(lookup_fn), skeleton_config(lookup_fn)


def people_message(state, header):
    msg = TrackedPeople(header=header, operator_id=state.operator_id)
    for p in state.people:
        msg.people.append(TrackedPerson(
            id=p.id, x_offset=int(p.body.x), y_offset=int(p.body.y), width=int(p.body.w), height=int(p.body.h),
            face_x_offset=int(max(0, p.face.x)), face_y_offset=int(max(0, p.face.y)),
            face_width=int(p.face.w), face_height=int(p.face.h), confidence=p.score, visible=p.visible,
            is_operator=p.is_operator, seen_s=p.seen_s, claim_progress=p.claim_progress))
    return msg


class OperatorPublisherNode:
    """Wires the operator tracker to H_Topic, the people list, the operator topic and an image."""

    def __init__(self, config, op_config, source, skeleton=None):
        self.config, self.source = config, source
        self.tracker = build_operator_tracker(op_config, config, clock=lambda: rospy.get_time())
        self.pipeline = LandmarkPipeline(source, self.tracker, config.rate_hz, config.frame_timeout_s)
        self.outputs = HolisticOutputs(config, self.tracker.layout, skeleton)
        self.people_pub = rospy.Publisher(op_config.people_topic, TrackedPeople, queue_size=10)
        self.operator_pub = rospy.Publisher(op_config.operator_topic, String, queue_size=1, latch=True)
        self.image_pub = AnnotatedImagePublisher(config.image_topic)
        self.operator_pub.publish(String(''))

    def spin(self):
        rospy.loginfo('operator publisher: %s landmarks of the operator from %s on %s; nobody in control',
                      self.config.solution, self.source.description, rospy.resolve_name(self.config.topic))
        outcome = self.pipeline.run(self._on_result, rospy.is_shutdown, self._on_idle)
        if outcome == 'ended':
            rospy.loginfo('%s ended: publishing "nobody" and exiting', self.source.description)
            self._publish_nobody()
            self.outputs.end()
            rospy.sleep(0.3)  # let the last "nobody" leave before the node goes
        self.tracker.close()

    def _on_result(self, result):
        state = self.tracker.state
        for event in state.events:
            if event.kind == 'claimed':
                rospy.loginfo('operator: %s claimed control', event.track_id)
            else:
                rospy.loginfo('operator: %s released control (%s)', event.track_id,
                              'out of view' if event.reason == 'lost' else 'release gesture')
            self.operator_pub.publish(String(state.operator_id))
        stamp = rospy.Time.from_sec(result.frame.stamp_s)
        shown = {state.operator_id: result.detection} if state.operator_id else {}
        # operator_id is set while someone holds control, found this frame or not.
        msg = self.outputs.publish(result.detection, stamp, result.frame, self.config.name, shown,
                                   operator_id=state.operator_id)
        self.people_pub.publish(people_message(state, msg.header))
        if self.image_pub.wanted:
            image = result.frame.image.copy()
            draw_people(image, state)
            draw_landmarks(image, result.detection.landmarks)
            draw_text_box(image, ['operator: %s' % (state.operator_id or 'nobody'),
                                  '%.0f fps' % self.pipeline.stats.fps])
            self.image_pub.publish(image, msg.header)

    def _on_idle(self, silent_s):
        rospy.logwarn_throttle(5.0, 'no frames from %s for %.1f s: publishing "nobody"'
                               % (self.source.description, silent_s))
        self._publish_nobody()

    def _publish_nobody(self):
        self.outputs.publish_nobody(rospy.Time.now())


def main():
    rospy.init_node('mediapipe')
    # Private parameters; the original project's /webcam and /enable_* also globally.
    config, op_config, skeleton = build_or_exit(lambda: configs(lookup_with_globals(GLOBAL_PARAMETERS)))
    try:
        source = build_or_exit(lambda: open_configured_source(config))
    except SourceError as exc:
        rospy.logfatal('%s: cannot read frames: %s', rospy.get_name(), exc)
        return 1
    OperatorPublisherNode(config, op_config, source, skeleton).spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
