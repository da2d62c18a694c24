#!/usr/bin/env python3
"""Publishes MediaPipe landmarks of every frame as sk_tracking/Holistic on ``H_Topic``.

Frames come from a camera, a video file, an image folder or a sensor_msgs/Image topic
(``source: topic:NAME``). A frame with nobody in it is still published, every part
absent, so consumers can tell "no person" from "no frames". When the source ends the
node publishes one more all-absent message and exits 0, and so it does when the
recording schedule (parameters ``classes``, ``samples_per_class``, ``countdown``; see
sk_tracking.data.recording) has labelled every class; a source that does not open
ends the node with exit code 1 and a message naming it; a bad parameter, exit 2.

MediaPipe is warmed up (one inference on a blank frame of the source's size) before
the first frame is read, so a real-time video does not drop its first frames while the
models load. With ``video_time: true`` a recorded source (video, performance, folder)
is replayed in video time: every frame is processed, /clock follows the frames, and
each frame waits for the downstream nodes' acknowledgements (sk_tracking.perception.video_time).

(Not named mediapipe.py: run from scripts/, that name would shadow the mediapipe package.)
"""

import sys
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import Image

from sk_tracking.core.params import ParameterError
from sk_tracking.data.recording import schedule_from_params
from sk_tracking.msg import Holistic
from sk_tracking.perception.drawing import DisplayWindow, draw_landmarks, draw_text_box
from sk_tracking.perception.landmark_detector import LandmarkDetector
from sk_tracking.perception.pipeline import LandmarkPipeline
from sk_tracking.perception.publisher_config import publisher_config
from sk_tracking.perception.sources import ImageFolderSource, SourceError, is_camera_spec, open_source
from sk_tracking.perception.video_time import VideoClock, video_time_config
from sk_tracking.ros.convert import to_holistic
from sk_tracking.ros.params import lookup

TOPIC_PREFIX = 'topic:'


class HolisticPublisherNode:
    """Wires the perception pipeline to the Holistic and annotated-image topics."""

    def __init__(self, config, source, label_fn=None, schedule=None, video_time=None):
        self.config = config
        self.source = source
        self.video_time = video_time if video_time is not None and video_time.enabled else None
        self.schedule = schedule
        self.label_fn = label_fn or (schedule.label_frame if schedule else (lambda frame: config.name))
        self.detector = LandmarkDetector(
            config.solution, config.parts, static_image_mode=config.static_image_mode,
            min_detection_confidence=config.min_detection_confidence,
            min_tracking_confidence=config.min_tracking_confidence, mirrored=config.mirrored)
        # In video time nothing is paced by the wall clock: the lockstep sets the pace.
        self.pipeline = LandmarkPipeline(source, self.detector, 0.0 if self.video_time else config.rate_hz,
                                         config.frame_timeout_s)
        self.lockstep = self.clock = None
        if self.video_time:
            from sk_tracking.ros.lockstep import Lockstep
            # A folder plays at rate_hz when given; a video or a performance at its own rate.
            fps = config.rate_hz if config.rate_hz > 0 and isinstance(source, ImageFolderSource) else source.fps
            self.clock = VideoClock(fps, self.video_time.clock_start_s)
            self.lockstep = Lockstep(self.video_time, rospy.is_shutdown)
        self.pub = rospy.Publisher(config.topic, Holistic, queue_size=10)
        self.image_pub = rospy.Publisher(config.image_topic, Image, queue_size=1)
        self.diag_pub = rospy.Publisher('/diagnostics', DiagnosticArray, queue_size=1)
        self._bridge = None
        self._display = None
        self._last_size = (0, 0)
        self._diag_timer = rospy.Timer(rospy.Duration(1.0), self._publish_diagnostics)

    def spin(self):
        rospy.loginfo('publishing %s landmarks (%s) from %s on %s', self.config.solution,
                      ','.join(self.config.parts), self.source.description,
                      rospy.resolve_name(self.config.topic))
        size = getattr(self.source, 'frame_size', None) or (640, 480)
        rospy.loginfo('MediaPipe warmed up in %.2f s on a blank %dx%d frame',
                      self.pipeline.warm_up(size), size[0], size[1])
        before = None
        if self.lockstep is not None:
            before = self._advance_clock
            rospy.loginfo('video time: every frame at %.3g frames/s of ROS time; waiting on %s',
                          self.clock.fps, ', '.join(self.video_time.clock_sync_topics
                                                    + self.video_time.sync_topics) or 'nothing')
            self.lockstep.prime(self.clock.stamp_s(-1), self._publish_nobody, 6 * self.video_time.sync_timeout_s)
        outcome = self.pipeline.run(self._on_result, self._should_stop, self._on_idle,
                                    before_process=before)
        done = self.schedule is not None and self.schedule.done
        if done or outcome == 'ended':
            rospy.loginfo('%s; publishing "nobody" and exiting', 'recording schedule done' if done else
                          '%s ended after %d frames' % (self.source.description, self.pipeline.stats.frames))
            if self.lockstep is not None:
                end_s = self.clock.stamp_s(self.pipeline.stats.frames)
                self.lockstep.advance(end_s)
                self._publish_nobody(end_s)
                self.lockstep.wait_sync(end_s)
                rospy.loginfo('video time: %d frames in lockstep; acknowledgement timeouts: %s',
                              self.pipeline.stats.frames, self.lockstep.stats() or 'none')
            else:
                self._publish_nobody()
            time.sleep(0.3)  # let the last message leave (wall time: /clock no longer moves)
        self._diag_timer.shutdown()
        self.detector.close()
        if self._display is not None:
            self._display.close()

    def _advance_clock(self, frame):
        self.lockstep.advance(self.clock.stamp_s(frame.index))

    def _on_result(self, result):
        if self.lockstep is not None:
            stamp_s = self.clock.stamp_s(result.frame.index)
            self.lockstep.wait_clock_sync(stamp_s)
        else:
            stamp_s = result.frame.stamp_s
        msg = to_holistic(self.detector.layout, result.detection, rospy.Time.from_sec(stamp_s),
                          self.config.frame_id, self.label_fn(result.frame))
        self.pub.publish(msg)
        self._last_size = (result.detection.width, result.detection.height)
        if self.image_pub.get_num_connections() > 0 or self._display is not None or self.config.display:
            self._publish_annotated(result, msg)
        if self.lockstep is not None:
            self.lockstep.wait_sync(stamp_s)

    def _should_stop(self):
        return rospy.is_shutdown() or (self.schedule is not None and self.schedule.done)

    def _on_idle(self, silent_s):
        rospy.logwarn_throttle(5.0, 'no frames from %s for %.1f s: publishing "nobody"'
                               % (self.source.description, silent_s))
        self._publish_nobody()

    def _publish_nobody(self, stamp_s=None):
        stamp = rospy.Time.now() if stamp_s is None else rospy.Time.from_sec(stamp_s)
        msg = to_holistic(self.detector.layout, None, stamp, self.config.frame_id)
        msg.width, msg.height = self._last_size
        self.pub.publish(msg)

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
        if self.image_pub.get_num_connections() > 0:
            if self._bridge is None:
                from cv_bridge import CvBridge
                self._bridge = CvBridge()
            out = self._bridge.cv2_to_imgmsg(image, encoding='bgr8')
            out.header = msg.header
            self.image_pub.publish(out)
        if self.config.display:
            if self._display is None:
                self._display = DisplayWindow('sk_tracking ' + self.config.solution)
            self._display.show(image)

    def _publish_diagnostics(self, _event):
        stats = self.pipeline.stats
        status = DiagnosticStatus(level=DiagnosticStatus.OK, name=rospy.get_name() + ': perception',
                                  hardware_id=self.source.description,
                                  message='%.1f frames/s' % stats.fps)
        status.values = [KeyValue('frames', str(stats.frames)),
                         KeyValue('frames_per_s', '%.2f' % stats.fps),
                         KeyValue('mean_latency_ms', '%.1f' % (1000 * stats.mean_latency_s)),
                         KeyValue('mean_inference_ms', '%.1f' % (1000 * stats.mean_inference_s)),
                         KeyValue('dropped_stale_frames', str(self.pipeline.dropped))]
        array = DiagnosticArray()
        array.header.stamp = rospy.Time.now()
        array.status = [status]
        self.diag_pub.publish(array)


def open_configured_source(config, video_time=False):
    """The frame source the configuration names (an image topic or sources.open_source).

    In video time a recorded source is read as fast as the lockstep asks (never paced);
    a camera or an image topic runs on its own clock and is refused.

    Raises:
        SourceError: the source does not open.
        ParameterError: video time was asked for a live source.
    """
    if isinstance(config.source, str) and config.source.startswith(TOPIC_PREFIX):
        if video_time:
            raise ParameterError('parameter video_time: an image topic runs on its own clock; replay a bag '
                                 'with rosbag play --clock instead')
        from sk_tracking.ros.image_source import ImageTopicSource
        return ImageTopicSource(config.source[len(TOPIC_PREFIX):], roi=config.roi)
    if video_time and is_camera_spec(config.source):
        raise ParameterError('parameter video_time: camera %s runs in wall-clock time; video time needs a '
                             'video, a performance or an image folder' % config.source)
    return open_source(config.source, realtime=config.realtime and not video_time, loop=config.loop,
                       roi=config.roi, rate_hz=0.0 if video_time else config.rate_hz)


def main():
    rospy.init_node('mediapipe')
    try:
        config = publisher_config(lookup)
        schedule = schedule_from_params(lookup, log=rospy.loginfo)
        video_time = video_time_config(lookup)
        source = open_configured_source(config, video_time.enabled)
    except ParameterError as exc:
        rospy.logfatal('%s: %s', rospy.get_name(), exc)
        return 2
    except SourceError as exc:
        rospy.logfatal('%s: cannot read frames: %s', rospy.get_name(), exc)
        return 1
    HolisticPublisherNode(config, source, schedule=schedule, video_time=video_time).spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
