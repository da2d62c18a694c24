#!/usr/bin/env python3
"""Publishes MediaPipe landmarks of every frame as sk_tracking/Holistic on ``H_Topic``.

Frames come from a camera, a video file, an image folder or a sensor_msgs/Image topic
(``source: topic:NAME``). A frame with nobody in it is still published, every part
absent, so consumers can tell "no person" from "no frames". When the source ends the
node publishes one more all-absent message and exits 0, and so it does when the
recording schedule (parameters ``classes``, ``samples_per_class``, ``countdown``; see
sk_tracking.recording) has labelled every class; a source that does not open
ends the node with exit code 1 and a message naming it; a bad parameter, exit 2.

(Not named mediapipe.py: run from scripts/, that name would shadow the mediapipe package.)
"""

import sys

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from sensor_msgs.msg import Image

from sk_tracking.drawing import DisplayWindow, draw_landmarks, draw_text_box
from sk_tracking.params import ParameterError, publisher_config
from sk_tracking.perception import LandmarkDetector
from sk_tracking.pipeline import LandmarkPipeline
from sk_tracking.recording import schedule_from_params
from sk_tracking.ros.convert import to_holistic
from sk_tracking.ros.params import lookup
from sk_tracking.sources import SourceError, open_source
from sk_tracking.msg import Holistic

TOPIC_PREFIX = 'topic:'


class HolisticPublisherNode:
    """Wires the perception pipeline to the Holistic and annotated-image topics."""

    def __init__(self, config, source, label_fn=None, schedule=None):
        self.config = config
        self.source = source
        self.schedule = schedule
        self.label_fn = label_fn or (schedule.label_frame if schedule else (lambda frame: config.name))
        self.detector = LandmarkDetector(
            config.solution, config.parts, static_image_mode=config.static_image_mode,
            min_detection_confidence=config.min_detection_confidence,
            min_tracking_confidence=config.min_tracking_confidence, mirrored=config.mirrored)
        self.pipeline = LandmarkPipeline(source, self.detector, config.rate_hz, config.frame_timeout_s)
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
        outcome = self.pipeline.run(self._on_result, self._should_stop, self._on_idle)
        done = self.schedule is not None and self.schedule.done
        if done or outcome == 'ended':
            rospy.loginfo('%s; publishing "nobody" and exiting', 'recording schedule done' if done else
                          '%s ended after %d frames' % (self.source.description, self.pipeline.stats.frames))
            self._publish_nobody()
            rospy.sleep(0.3)  # let the last message leave before the node goes
        self._diag_timer.shutdown()
        self.detector.close()
        if self._display is not None:
            self._display.close()

    def _on_result(self, result):
        stamp = rospy.Time.from_sec(result.frame.stamp_s)
        msg = to_holistic(self.detector.layout, result.detection, stamp, self.config.frame_id,
                          self.label_fn(result.frame))
        self.pub.publish(msg)
        self._last_size = (result.detection.width, result.detection.height)
        if self.image_pub.get_num_connections() > 0 or self._display is not None or self.config.display:
            self._publish_annotated(result, msg)

    def _should_stop(self):
        return rospy.is_shutdown() or (self.schedule is not None and self.schedule.done)

    def _on_idle(self, silent_s):
        rospy.logwarn_throttle(5.0, 'no frames from %s for %.1f s: publishing "nobody"'
                               % (self.source.description, silent_s))
        self._publish_nobody()

    def _publish_nobody(self):
        msg = to_holistic(self.detector.layout, None, rospy.Time.now(), self.config.frame_id)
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


def open_configured_source(config):
    """The frame source the configuration names (an image topic or sources.open_source)."""
    if isinstance(config.source, str) and config.source.startswith(TOPIC_PREFIX):
        from sk_tracking.ros.image_source import ImageTopicSource
        return ImageTopicSource(config.source[len(TOPIC_PREFIX):], roi=config.roi)
    return open_source(config.source, realtime=config.realtime, loop=config.loop,
                       roi=config.roi, rate_hz=config.rate_hz)


def main():
    rospy.init_node('mediapipe')
    try:
        config = publisher_config(lookup)
        schedule = schedule_from_params(lookup, log=rospy.loginfo)
    except ParameterError as exc:
        rospy.logfatal('%s: %s', rospy.get_name(), exc)
        return 2
    try:
        source = open_configured_source(config)
    except SourceError as exc:
        rospy.logfatal('%s: cannot read frames: %s', rospy.get_name(), exc)
        return 1
    HolisticPublisherNode(config, source, schedule=schedule).spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
