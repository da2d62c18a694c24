#!/usr/bin/env python3
"""Publishes the *operator's* landmarks on ``H_Topic``; every tracked body on REP 155's ``humans/bodies``.

Like holistic_publisher.py (same source, solution and part parameters, same Holistic
messages), but it tracks every person in view (sk_tracking.people.finder) and only the person
who claimed control with the claim gesture (sk_tracking.people.arbiter) reaches ``H_Topic``;
``operator_id`` says who. Every tracked person goes out on the REP 155 (ROS4HRI) topics
(sk_tracking.ros.hri_bodies: ``humans/bodies/tracked`` ids, per body ``roi`` and
``skeleton2d``) and on ``tracked_people`` (TrackedPeople: boxes, who holds control, the
claim's progress). While nobody holds control every message is "nobody" (all
parts absent), so the detector sends no gesture and robot control keeps the robot
stopped. Control changes are logged and published, latched, on ``operator``
(std_msgs/String, "" = nobody). The operator is shown in RViz as in holistic_publisher.py:
skeleton markers on ``skeleton`` and the TF frame ``body_<body id>`` (body_kqzra1, ...),
while they hold control and are found (only their landmarks are computed). Its frame rate
and latency go to /diagnostics as ``<node>: perception``. Messages carry an
image topic's own frame_id. Parameters: sk_tracking.people.operator_config (docs/parameters.md). A bad parameter ends
the node with exit code 2, a source that does not open with 1.

With ``video_time: true`` a recorded source is replayed in video time, as by
holistic_publisher.py (sk_tracking.ros.video_replay): every frame is processed, /clock
follows the frames, each frame waits for the ``sync_topics``, and the tracker and the
arbiter count the frames' stamps, so the claim's hold and every timeout mean the same on
a slow or busy machine as on a fast one.
"""

import sys
import time

import rospy
from std_msgs.msg import String

from sk_tracking.msg import TrackedPeople, TrackedPerson
from sk_tracking.people.operator_config import operator_node_config
from sk_tracking.people.operator_factory import build_operator_tracker
from sk_tracking.people.operator_view import draw_people
from sk_tracking.perception.drawing import draw_landmarks, draw_text_box
from sk_tracking.perception.pipeline import LandmarkPipeline
from sk_tracking.perception.publisher_config import GLOBAL_PARAMETERS
from sk_tracking.perception.sources import SourceError
from sk_tracking.ros.hri_bodies import BodiesPublisher, roi_message
from sk_tracking.ros.params import build_or_exit, init_node, lookup_with_globals
from sk_tracking.ros.perception_node import (AnnotatedImagePublisher, HolisticOutputs, open_configured_source,
                                             start_perception_diagnostics)


def people_message(state, header, width, height):
    msg = TrackedPeople(header=header, operator_id=state.operator_id)
    for p in state.people:
        msg.people.append(TrackedPerson(
            id=p.id, body=roi_message(p.body, width, height), face=roi_message(p.face, width, height),
            confidence=p.score, visible=p.visible, is_operator=p.is_operator, first_seen=rospy.Time.from_sec(max(0.0, p.first_seen_s)),
            claim_progress=p.claim_progress))
    return msg


class OperatorPublisherNode:
    """Wires the operator tracker to H_Topic, the people list, the operator topic and an image."""

    def __init__(self, config, op_config, hri, source, skeleton=None, video_time=None):
        self.config, self.source = config, source
        self.replay = None
        self._frame_stamp_s = None
        if video_time is not None and video_time.enabled:
            from sk_tracking.ros.video_replay import VideoReplay
            self.replay = VideoReplay(video_time, source, config.rate_hz)
        self.tracker = build_operator_tracker(op_config, config, clock=self._now_s)
        # In video time nothing is paced by the wall clock: the lockstep sets the pace.
        self.pipeline = LandmarkPipeline(source, self.tracker, 0.0 if self.replay else config.rate_hz,
                                         config.frame_timeout_s)
        self.outputs = HolisticOutputs(config, self.tracker.layout, skeleton)
        self.people_pub = rospy.Publisher(op_config.people_topic, TrackedPeople, queue_size=10)
        self.bodies = BodiesPublisher(hri)
        self.operator_pub = rospy.Publisher(op_config.operator_topic, String, queue_size=1, latch=True)
        self.image_pub = AnnotatedImagePublisher(config.image_topic, self.outputs)
        self.operator_pub.publish(String(''))
        self.diagnostics = start_perception_diagnostics(self.pipeline, source)

    def _now_s(self):
        """The tracker's and arbiter's clock: the frame's stamp in video time, else ROS time."""
        if self.replay is not None and self._frame_stamp_s is not None:
            return self._frame_stamp_s
        return rospy.get_time()

    def _before_process(self, frame):
        self._frame_stamp_s = self.replay.clock.stamp_s(frame.index)
        self.replay.before_process(frame)

    def spin(self):
        rospy.loginfo('operator publisher: %s landmarks of the operator from %s on %s; nobody in control',
                      self.config.solution, self.source.description, rospy.resolve_name(self.config.topic))
        if self.replay is not None:
            self.replay.start(self._publish_nobody)
        outcome = self.pipeline.run(self._on_result, rospy.is_shutdown, self._on_idle,
                                    before_process=self._before_process if self.replay else None)
        if outcome == 'ended':
            rospy.loginfo('%s ended after %d frames: publishing "nobody" and exiting', self.source.description,
                          self.pipeline.stats.frames)
            if self.replay is not None:
                self.replay.finish(self.pipeline.stats.frames, self._publish_nobody)
            else:
                self._publish_nobody()
            self.outputs.end()
            self.bodies.end(rospy.Time.now(), self.outputs.frame_id)
            time.sleep(0.3)  # let the last "nobody" leave (wall time: in video time /clock no longer moves)
        self.diagnostics.stop()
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
        stamp_s = self.replay.stamp_s(result.frame) if self.replay is not None else result.frame.stamp_s
        stamp = rospy.Time.from_sec(stamp_s)
        shown = {state.operator_id: result.detection} if state.operator_id else {}
        # operator_id is set while someone holds control, found this frame or not.
        msg = self.outputs.publish(result.detection, stamp, result.frame, self.config.name, shown,
                                   operator_id=state.operator_id)
        height, width = result.frame.image.shape[:2]
        self.people_pub.publish(people_message(state, msg.header, width, height))
        self.bodies.publish(state, msg.header, width, height, self._now_s())
        if self.image_pub.wanted:
            image = result.frame.image.copy()
            draw_people(image, state)
            draw_landmarks(image, result.detection.landmarks)
            draw_text_box(image, ['operator: %s' % (state.operator_id or 'nobody'),
                                  '%.0f fps' % self.pipeline.stats.fps])
            self.image_pub.publish(image, msg.header)
        if self.replay is not None:
            self.replay.acknowledged(stamp_s)

    def _on_idle(self, silent_s):
        rospy.logwarn_throttle(5.0, 'no frames from %s for %.1f s: publishing "nobody"'
                               % (self.source.description, silent_s))
        self._publish_nobody()

    def _publish_nobody(self, stamp_s=None):
        self.outputs.publish_nobody(rospy.Time.now() if stamp_s is None else rospy.Time.from_sec(stamp_s))


def main():
    init_node('mediapipe')
    # Private parameters; the original project's /webcam and /enable_* also globally.
    node_config = build_or_exit(lambda: operator_node_config(lookup_with_globals(GLOBAL_PARAMETERS)))
    config, video_time = node_config.publisher, node_config.video_time
    try:
        # A source its mode refuses (video time on a camera) is a bad parameter, exit 2.
        source = build_or_exit(lambda: open_configured_source(config, video_time.enabled, images_only=True))
    except SourceError as exc:
        rospy.logfatal('%s: cannot read frames: %s', rospy.get_name(), exc)
        return 1
    OperatorPublisherNode(config, node_config.operator, node_config.hri, source, node_config.skeleton,
                          video_time).spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
