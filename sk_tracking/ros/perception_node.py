"""ROS glue the two perception nodes share (holistic_publisher.py, operator_publisher.py).

- :class:`HolisticOutputs`: a frame's landmarks out on ``H_Topic`` and its people as
  skeleton markers and TF (:mod:`sk_tracking.ros.people_viz`), all in the frame's frame_id;
- :func:`open_configured_source`: the frame source of the ``source`` parameter, with the
  ROS openers (``topic:``, ``compressed:``, ``bag:``) registered (sk_tracking.ros.source_openers);
- :class:`AnnotatedImagePublisher`: a drawn frame out as sensor_msgs/Image and as a JPEG
  sensor_msgs/CompressedImage on ``<topic>/compressed``, each converted only when someone
  listens to it;
- :func:`start_perception_diagnostics`: the perception loop's rates and latencies on
  /diagnostics (:func:`perception_status`, about :func:`source_hardware_id`);
- :func:`frame_id_of`: the frame a result is in: the input image's own ``frame_id`` when it
  came from an image topic, else the ``frame_id`` parameter.
"""

import os

import rospy
from sensor_msgs.msg import CameraInfo, CompressedImage, Image

from sk_tracking.core import health
from sk_tracking.msg import Holistic
from sk_tracking.perception.camera_model import camera_info_topic_for
from sk_tracking.perception.image_messages import JPEG_FORMAT, encode_jpeg
from sk_tracking.ros.camera_info import FrameCamera, camera_info_message
from sk_tracking.ros.convert import to_holistic
from sk_tracking.ros.people_viz import PeopleViz
from sk_tracking.ros.source_openers import open_configured_source  # noqa: F401 (the nodes' import)


def frame_id_of(frame, default):
    """The input image's frame_id (image topics), else ``default`` (the ``frame_id`` parameter)."""
    return getattr(frame, 'frame_id', None) or default


class HolisticOutputs:
    """What a perception node publishes per frame: H_Topic, and its people in RViz.

    Every message of a frame carries the frame's frame_id (:func:`frame_id_of`); a
    "nobody" message carries the latest input's, so a consumer sees one frame throughout.

    Args:
        config: the node's PublisherConfig (``topic``, ``frame_id``, ``mirrored``).
        layout: the Layout of the messages.
        skeleton: a SkeletonConfig, or None for no markers and no TF.

    People are placed with each frame's camera model (:class:`sk_tracking.ros.camera_info.FrameCamera`:
    a calibration file, a CameraInfo topic or the field of view of the full image).
    """

    def __init__(self, config, layout, skeleton=None):
        self.layout = layout
        self.default_frame_id = self.frame_id = config.frame_id
        self.pub = rospy.Publisher(config.topic, Holistic, queue_size=10)
        self.people = PeopleViz(skeleton, config.mirrored) if skeleton is not None else None
        self.camera = FrameCamera(skeleton, config.source) if skeleton is not None else None
        #: The CameraModel of the latest frame (None: no skeleton, or a model that does not fit it).
        self.camera_model = None
        self._last_size = (0, 0)

    def publish(self, detection, stamp, frame, name='', people=None, operator_id=None):
        """Publishes one frame's Holistic message (returned) and its people.

        Args:
            detection: the frame's Detection. stamp: rospy.Time. frame: the sources.Frame.
            name: the class label of the message.
            people: dict body id -> Detection of the people to show (None: nobody).
            operator_id: the message's operator_id (the operator publisher's).
        """
        self.frame_id = frame_id_of(frame, self.default_frame_id)
        msg = to_holistic(self.layout, detection, stamp, self.frame_id, name)
        if operator_id is not None:
            msg.operator_id = operator_id
        self.pub.publish(msg)
        self._last_size = (detection.width, detection.height)
        if self.people is not None:
            camera = self.camera_model = self.camera.for_frame(frame)
            self.people.publish(stamp, self.frame_id, people if camera is not None else {}, camera)
        return msg

    def republish(self, msg, stamp):
        """Sends a recorded Holistic message on again, stamped ``stamp`` (a bag's replay).

        Its own frame_id, parts, size and Name are kept; no people are shown.
        """
        msg.header.stamp = stamp
        self.frame_id = msg.header.frame_id or self.default_frame_id
        msg.header.frame_id = self.frame_id
        self.pub.publish(msg)
        self._last_size = (msg.width, msg.height)
        return msg

    def publish_nobody(self, stamp):
        """An all-absent message (the last image's size) and no people."""
        msg = to_holistic(self.layout, None, stamp, self.frame_id)
        msg.width, msg.height = self._last_size
        self.pub.publish(msg)
        if self.people is not None:
            self.people.publish(stamp, self.frame_id, {})
        return msg

    def end(self):
        """The source ended: every skeleton is removed (DELETEALL)."""
        if self.people is not None:
            self.people.clear(rospy.Time.now(), self.frame_id)


def compressed_topic(topic):
    """image_transport's name of a topic's compressed form: ``<topic>/compressed``."""
    return topic.rstrip('/') + '/compressed'


class AnnotatedImagePublisher:
    """Publishes drawn frames as bgr8 sensor_msgs/Image on ``topic`` and as JPEG
    sensor_msgs/CompressedImage on ``<topic>/compressed`` (image_transport's naming, for a
    viewer over Wi-Fi), both queue 1; each is converted only while someone subscribes to it.

    With ``outputs`` (the node's HolisticOutputs, people shown), each image also goes out
    with the camera model its skeleton was placed with, as sensor_msgs/CameraInfo beside it
    (``topic``'s namespace + ``camera_info``, image_transport's convention), unless that is
    the very CameraInfo topic the node follows (an image topic in the node's namespace).
    """

    #: The CameraInfo publisher beside the image and the outputs whose camera model it sends (None: none).
    info_pub = None
    _outputs = None

    def __init__(self, topic, outputs=None):
        self.pub = rospy.Publisher(topic, Image, queue_size=1)
        self.compressed_pub = rospy.Publisher(compressed_topic(topic), CompressedImage, queue_size=1)
        self._bridge = None
        self._outputs = outputs
        camera = getattr(outputs, 'camera', None)
        if camera is not None:
            info_topic = camera_info_topic_for(rospy.resolve_name(topic))
            if info_topic == camera.topic:
                rospy.loginfo('the camera model is not published beside %s: %s is the input', topic, info_topic)
            else:
                self.info_pub = rospy.Publisher(info_topic, CameraInfo, queue_size=1)

    @property
    def wanted(self):
        """Someone subscribes to any of them: worth drawing a frame for."""
        return (self.pub.get_num_connections() > 0 or self.compressed_pub.get_num_connections() > 0
                or (self.info_pub is not None and self.info_pub.get_num_connections() > 0))

    def publish(self, image, header):
        """Sends ``image`` (BGR uint8) with ``header`` (the Holistic message's stamp and frame)
        to whichever of the topics has subscribers, and the frame's camera model beside it."""
        if self.pub.get_num_connections() > 0:
            if self._bridge is None:
                from cv_bridge import CvBridge
                self._bridge = CvBridge()
            out = self._bridge.cv2_to_imgmsg(image, encoding='bgr8')
            out.header = header
            self.pub.publish(out)
        if self.compressed_pub.get_num_connections() > 0:
            self.compressed_pub.publish(CompressedImage(header=header, format=JPEG_FORMAT, data=encode_jpeg(image)))
        model = self._outputs.camera_model if self._outputs is not None else None
        if self.info_pub is not None and model is not None and self.info_pub.get_num_connections() > 0:
            self.info_pub.publish(camera_info_message(model, header))


#: An image topic that refused an image within this many seconds is reported as WARN.
REJECTED_RECENT_S = 5.0


def perception_status(stats, dropped, source=None, workers=1, failure=''):
    """The perception loop's frame rate, latency and dropped frames, as a health.Status.

    Args:
        stats: the pipeline's RunningStats.
        dropped: frames a live source delivered that were replaced unprocessed.
        source: the frame source; an image topic's refused images (``rejections``, an
            EventRate, and ``last_rejection``) are counted, and WARN while they come.
        workers: the detector's worker processes (sk_tracking.perception.worker_pool).
        failure: why the node is ending (a dead worker): the status is ERROR with it.
    """
    rejections = source.rejections
    level, message = health.OK, '%.1f frames/s' % stats.fps
    if rejections is not None:
        age_s = rejections.age_s()
        if age_s is not None and age_s < REJECTED_RECENT_S:
            level = health.WARN
            message += '; dropping unusable images: %s' % source.last_rejection
    if failure:
        level, message = health.ERROR, failure
    values = [('frames', str(stats.frames)),
              ('frames_per_s', '%.2f' % stats.fps),
              ('mean_latency_ms', '%.1f' % (1000 * stats.mean_latency_s)),
              ('mean_inference_ms', '%.1f' % (1000 * stats.mean_inference_s)),
              ('dropped_stale_frames', str(dropped)),
              ('workers', str(workers))]
    if rejections is not None:
        values.append(('rejected_images', str(rejections.count)))
    return health.Status(level, message, values)


def source_hardware_id(description):
    """The /diagnostics hardware_id of a frame source, from its ``description``.

    ``camera 0``, ``camera /dev/video2`` and ``image topic /camera/image_raw`` stay as they
    are; a file or folder is named without its directories (``video clip.mp4``), which
    would only say where one user keeps their media.
    """
    kind, _, rest = description.partition(' ')
    if kind in ('video', 'images', 'performance') and rest:
        rest = os.path.basename(rest.rstrip(os.sep)) or rest
        return '%s %s' % (kind, rest)
    return description


def start_perception_diagnostics(pipeline, source, workers=1, failure=lambda: ''):
    """``<node>: perception`` on /diagnostics, about ``source``, from a wall-clock thread.

    ``failure()`` says why the node is ending ('' while it runs): the status is then ERROR.
    """
    from sk_tracking.ros.diagnostics import Diagnostics
    return Diagnostics([('perception', lambda: perception_status(pipeline.stats, pipeline.dropped, source,
                                                                   workers, failure()))],
                       hardware_id=source_hardware_id(source.description))
