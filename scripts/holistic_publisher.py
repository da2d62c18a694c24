#!/usr/bin/env python3
"""Publishes MediaPipe landmarks of every frame as sk_tracking/Holistic on ``H_Topic``.

Frames come from a camera, a video file, an image folder, a performance, a
sensor_msgs/Image topic (``source: topic:NAME``; then every message carries the image's
own frame_id) or a bag (``source: bag:FILE[:TOPIC]``: its images through MediaPipe, or
its recorded Holistic messages sent on again without MediaPipe,
sk_tracking.ros.holistic_replay). Each
person found is also shown in RViz: skeleton markers on ``skeleton`` and the TF frame
``body_<body_id>`` (sk_tracking.ros.people_viz). A frame with nobody in it is still published, every part
absent, so consumers can tell "no person" from "no frames". When the source ends the
node publishes one more all-absent message and exits 0, and so it does when the
recording schedule (parameters ``classes``, ``samples_per_class``, ``countdown``; see
sk_tracking.data.recording_schedule) has labelled every class; a source that does not open
ends the node with exit code 1 and a message naming it; a bad parameter, exit 2.

MediaPipe is warmed up (one inference on a blank frame of the source's size) before
the first frame is read, so a real-time video does not drop its first frames while the
models load. With ``video_time: true`` a recorded source (video, performance, folder)
(or a bag, at its recorded times) is replayed in video time: every frame is processed, /clock follows the frames, and
each frame waits for the downstream nodes' acknowledgements (sk_tracking.perception.video_time).

(Not named mediapipe.py: run from scripts/, that name would shadow the mediapipe package.)
"""

import sys
import time

import rospy

from sk_tracking.data.recording_schedule import schedule_from_params
from sk_tracking.perception.drawing import DisplayWindow, connections, draw_landmarks, draw_text_box
from sk_tracking.perception.pipeline import LandmarkPipeline
from sk_tracking.perception.publisher_config import GLOBAL_PARAMETERS, publisher_config
from sk_tracking.perception.skeleton_config import skeleton_config
from sk_tracking.perception.sources import SourceError
from sk_tracking.perception.video_time import video_time_config
from sk_tracking.perception.worker_pool import StartCancelled, WorkerError, build_detector
from sk_tracking.ros.params import build_or_exit, init_node, lookup_with_globals
from sk_tracking.ros.perception_node import (AnnotatedImagePublisher, HolisticOutputs, open_configured_source,
                                             start_perception_diagnostics)


class HolisticPublisherNode:
    """Wires the perception pipeline to H_Topic, the skeleton markers, TF and the annotated image."""

    def __init__(self, config, source, skeleton=None, label_fn=None, schedule=None, video_time=None):
        self.config = config
        self.source = source
        self.schedule = schedule
        self.label_fn = label_fn or (schedule.label_frame if schedule
                                     else (lambda frame, detection, layout: config.name))
        # One worker: MediaPipe in this process; more: a pool of processes fed in turn.
        self.detector = build_detector(
            config.workers, should_stop=rospy.is_shutdown, solution=config.solution, parts=config.parts,
            static_image_mode=config.static_image_mode,
            min_detection_confidence=config.min_detection_confidence,
            min_tracking_confidence=config.min_tracking_confidence, mirrored=config.mirrored)
        # With workers MediaPipe is imported only inside them, but the skeleton markers and the
        # annotated image draw its connection tables: import them now, not at the first person.
        for part in self.detector.layout.parts:
            connections(part)
        self.replay = None
        if video_time is not None and video_time.enabled:
            from sk_tracking.ros.video_replay import VideoReplay
            self.replay = VideoReplay(video_time, source, config.rate_hz)
        # In video time nothing is paced by the wall clock: the lockstep sets the pace.
        self.pipeline = LandmarkPipeline(source, self.detector, 0.0 if self.replay else config.rate_hz,
                                         config.frame_timeout_s)
        self.outputs = HolisticOutputs(config, self.detector.layout, skeleton)
        self.body_id = skeleton.body_id if skeleton is not None else ''
        self.image_pub = AnnotatedImagePublisher(config.image_topic, self.outputs)
        self._display = None
        self.failure = ''  # why the node ends, for /diagnostics (a dead worker)
        self.diagnostics = start_perception_diagnostics(self.pipeline, source, config.workers,
                                                        failure=lambda: self.failure)

    def spin(self):
        """Runs until the source ends or shutdown; returns the exit code (1: a worker died)."""
        try:
            self._spin()
        except WorkerError as exc:
            # Reported on /diagnostics and in the log; the launch file decides on a respawn.
            self.failure = str(exc)
            self.diagnostics.update_now()
            rospy.logfatal('%s: %s; exiting', rospy.get_name(), exc)
            time.sleep(0.3)  # let the ERROR status leave
            return 1
        finally:
            self.diagnostics.stop()
            self.detector.close()
            if self._display is not None:
                self._display.close()
        return 0

    def _spin(self):
        rospy.loginfo('publishing %s landmarks (%s) from %s on %s with %d detector worker%s', self.config.solution,
                      ','.join(self.config.parts), self.source.description,
                      rospy.resolve_name(self.config.topic), self.config.workers,
                      '' if self.config.workers == 1 else 's')
        size = self.source.frame_size or (640, 480)
        rospy.loginfo('MediaPipe warmed up in %.2f s on a blank %dx%d frame',
                      self.pipeline.warm_up(size), size[0], size[1])
        if self.replay is not None:
            self.replay.start(self._publish_nobody)
        outcome = self.pipeline.run(self._on_result, self._should_stop, self._on_idle,
                                    before_process=self.replay.before_process if self.replay else None)
        done = self.schedule is not None and self.schedule.done
        if done or outcome == 'ended':
            rospy.loginfo('%s; publishing "nobody" and exiting', 'recording schedule done' if done else
                          '%s ended after %d frames' % (self.source.description, self.pipeline.stats.frames))
            if self.replay is not None:
                self.replay.finish(self.pipeline.stats.frames, self._publish_nobody)
            else:
                self._publish_nobody()
            self.outputs.end()
            time.sleep(0.3)  # let the last message leave (wall time: /clock no longer moves)

    def _on_result(self, result):
        stamp_s = self.replay.stamp_s(result.frame) if self.replay is not None else result.frame.stamp_s
        msg = self.outputs.publish(result.detection, rospy.Time.from_sec(stamp_s), result.frame,
                                   self.label_fn(result.frame, result.detection, self.detector.layout),
                                   {self.body_id: result.detection})
        if self.image_pub.wanted or self._display is not None or self.config.display:
            self._publish_annotated(result, msg)
        if self.replay is not None:
            self.replay.acknowledged(stamp_s)

    def _should_stop(self):
        return rospy.is_shutdown() or (self.schedule is not None and self.schedule.done)

    def _on_idle(self, silent_s):
        rospy.logwarn_throttle(5.0, 'no frames from %s for %.1f s: publishing "nobody"'
                               % (self.source.description, silent_s))
        self._publish_nobody()

    def _publish_nobody(self, stamp_s=None):
        self.outputs.publish_nobody(rospy.Time.now() if stamp_s is None else rospy.Time.from_sec(stamp_s))

    def _publish_annotated(self, result, msg):
        image = result.frame.image.copy()
        draw_landmarks(image, result.detection.landmarks)
        found = [p for p, ok in zip(msg.parts, msg.present) if ok]
        lines = ['%s  %.0f fps' % (self.config.solution, self.pipeline.stats.fps),
                 'found: %s' % (', '.join(found) or 'nobody')]
        if msg.Name:
            lines.append('class: %s' % msg.Name)
        if self.schedule is not None:
            lines.extend(self.schedule.status_lines())
        draw_text_box(image, lines)
        if self.image_pub.wanted:
            self.image_pub.publish(image, msg.header)
        if self.config.display:
            if self._display is None:
                self._display = DisplayWindow('sk_tracking ' + self.config.solution)
            self._display.show(image)


def configure(lookup_fn):
    """The publisher's, the skeleton's, the recording schedule's and video time's configurations."""
    return (publisher_config(lookup_fn), skeleton_config(lookup_fn),
            schedule_from_params(lookup_fn, log=rospy.loginfo), video_time_config(lookup_fn))


def main():
    init_node('mediapipe')  # rospy.init_node, after a check of _name:=value arguments
    # Private parameters; the original project's /webcam and /enable_* also globally.
    config, skeleton, schedule, video_time = build_or_exit(
        lambda: configure(lookup_with_globals(GLOBAL_PARAMETERS)))
    try:
        # A source its mode refuses (video time on a camera) is a bad parameter, exit 2.
        source = build_or_exit(lambda: open_configured_source(config, video_time.enabled))
    except SourceError as exc:
        rospy.logfatal('%s: cannot read frames: %s', rospy.get_name(), exc)
        return 1
    if source.landmark_messages:  # a bag of Holistic messages: sent on as recorded
        from sk_tracking.ros.holistic_replay import HolisticRepublisher
        HolisticRepublisher(config, source, video_time).spin()
        return 0
    try:
        node = HolisticPublisherNode(config, source, skeleton, schedule=schedule, video_time=video_time)
    except WorkerError as exc:  # a worker that could not build its MediaPipe graph
        rospy.logfatal('%s: %s', rospy.get_name(), exc)
        source.close()
        return 1
    except StartCancelled:  # SIGINT while the workers loaded MediaPipe
        source.close()
        return 0
    return node.spin()


if __name__ == '__main__':
    sys.exit(main())
