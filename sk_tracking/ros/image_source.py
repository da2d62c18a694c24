"""A frame source fed by a sensor_msgs/Image or sensor_msgs/CompressedImage topic, keeping only
the newest image.

The topic's type is the one the master lists for it (``source: topic:NAME``), or
CompressedImage whatever the master says (``compressed:NAME``). A topic nobody
advertises yet is read as an Image meanwhile, and the master is asked again every
:data:`LOOK_PERIOD_S` for :data:`ADVERTISE_WAIT_S`: when its publisher comes up with
CompressedImage, the subscription changes to it. A topic of another type is refused
(SourceError) at start, or logged as an error when it turns up later. A CompressedImage
(JPEG or PNG, as image_transport's ``compressed`` plugin sends it) is decoded with OpenCV
(:func:`sk_tracking.perception.image_messages.image_from_message`).

Every image goes through :func:`to_bgr` first: one whose fields do not describe a
usable image (:func:`sk_tracking.perception.image_message.image_message_problem`: a 0
width, an encoding cv_bridge cannot turn into bgr8, a step or data length that does not
match, a huge size), that cv_bridge still refuses, or that the roi misses, is dropped,
logged throttled and counted (``rejected``, on the perception status in /diagnostics):
no message ends a node (issue #26). So is a CompressedImage that
:func:`sk_tracking.perception.image_message.compressed_image_problem` refuses (no JPEG or
PNG, a format naming another codec, a depth image, too many bytes, a declared size out of
bounds) or that does not decode.
"""

import threading
import time
import xmlrpc.client

import rospy
from sensor_msgs.msg import CompressedImage, Image

from sk_tracking.core.errors import DataError
from sk_tracking.core.health import EventRate
from sk_tracking.core.names import frame_id_problem
from sk_tracking.perception import image_messages
from sk_tracking.perception.image_message import COMPRESSED_TYPE, IMAGE_TYPE, image_message_problem, image_topic_type
from sk_tracking.perception.sources import PUSH, Frame, FrameSource, SourceError, crop, crop_region, parse_roi

#: Seconds between two warnings about dropped images.
WARN_PERIOD_S = 5.0
#: How long a topic nobody advertises yet is looked for on the master, seconds.
ADVERTISE_WAIT_S = 60.0
#: Seconds between two looks at the master while the topic is not advertised.
LOOK_PERIOD_S = 0.5
#: Seconds between two "still waiting" lines.
WAITING_LOG_PERIOD_S = 10.0


class TopicImageError(DataError):
    """An Image message that cannot be used; the message says why."""


def to_bgr(bridge, msg):
    """The message's pixels as an (h, w, 3) uint8 BGR array.

    Args:
        bridge: a cv_bridge.CvBridge.
        msg: a sensor_msgs/Image (any fields: it comes from the network).

    Raises:
        TopicImageError: naming what is wrong with the message.
    """
    problem = image_message_problem(msg.width, msg.height, msg.encoding, msg.step, len(msg.data))
    if problem:
        raise TopicImageError(problem)
    try:
        image = bridge.imgmsg_to_cv2(msg, desired_encoding='bgr8')
    except Exception as exc:  # cv_bridge raises CvBridgeError, TypeError, ValueError alike
        raise TopicImageError('cv_bridge: %s' % exc) from None
    if getattr(image, 'ndim', 0) != 3 or image.shape[2] != 3 or image.dtype.name != 'uint8' or not image.size:
        raise TopicImageError('cv_bridge gave %r, not a bgr8 image' % (getattr(image, 'shape', None),))
    return image


def compressed_to_bgr(msg):
    """A sensor_msgs/CompressedImage's pixels as an (h, w, 3) uint8 BGR array.

    Raises:
        TopicImageError: naming what is wrong with the message.
    """
    try:
        return image_messages.image_from_message(msg)
    except image_messages.ImageConversionError as exc:
        raise TopicImageError(str(exc)) from None


def advertised_type(topic):
    """The type the master lists for ``topic`` (a resolved name), or None while nobody advertises it.

    Raises:
        OSError, rospy.ROSException, xmlrpc.client.Error: the master did not answer.
    """
    return dict(rospy.get_published_topics()).get(topic)


class ImageTopicSource(FrameSource):
    """Subscribes to an image topic; ``get()`` returns the newest frame not yet taken.

    The subscription uses queue_size=1 and a large buff_size, so frames that arrive while
    MediaPipe is busy replace each other instead of queueing.

    Args:
        topic: the image topic (relative names resolve in the node's namespace).
        roi: optional (x, y, w, h) crop.
        compressed: read it as a CompressedImage whatever the master lists (until the
            topic is advertised, it would be read as an Image).
        wait_s: how long a topic not advertised yet is looked for on the master.

    Raises:
        SourceError: the topic is advertised with a type that is no image (or, with
            ``compressed``, with another type than CompressedImage).
    """

    live = True
    delivery = PUSH  # get(timeout_s) returns the newest frame, ended says the stream is over

    def __init__(self, topic, roi=None, compressed=False, wait_s=ADVERTISE_WAIT_S):
        from cv_bridge import CvBridge
        self.topic = rospy.resolve_name(topic)
        self.description = 'image topic %s' % self.topic
        self.roi = parse_roi(roi)
        self._bridge = CvBridge()
        self._cond = threading.Condition()
        self._frame = None
        self.frames_read = 0
        self.dropped = 0
        self.rejections = EventRate()
        self.last_rejection = ''
        self.error = None
        self.ended = False
        self._sub, self.message_type, self._closed = None, None, False
        self._sub_lock = threading.Lock()
        kind = self._type_at_start(compressed, wait_s)
        self._subscribe(kind or IMAGE_TYPE)
        if kind is None:
            threading.Thread(target=self._watch_type, args=(wait_s,), name='image-topic-type', daemon=True).start()

    def _type_at_start(self, compressed, wait_s):
        try:
            advertised = advertised_type(self.topic)
        except (OSError, rospy.ROSException, xmlrpc.client.Error):
            advertised = None  # the watch asks again
        try:
            kind = image_topic_type(advertised, compressed)
        except ValueError as exc:
            raise SourceError('%s %s' % (self.description, exc)) from None
        if kind is None:
            rospy.loginfo('%s is not advertised yet: reading it as %s until its publisher comes up '
                          '(looking for %.0f s; compressed:%s reads a CompressedImage at once)',
                          self.description, IMAGE_TYPE, wait_s, self.topic)
        return kind

    def _subscribe(self, kind):
        """(Re)subscribes as ``kind`` (rospy takes one type per topic and process: the old one goes first)."""
        with self._sub_lock:
            if self._closed:
                return
            if self._sub is not None:
                self._sub.unregister()
            self.message_type = kind
            data_class = CompressedImage if kind == COMPRESSED_TYPE else Image
            self._sub = rospy.Subscriber(self.topic, data_class, self._on_image, queue_size=1, buff_size=2 ** 24)

    def _watch_type(self, wait_s):
        """Asks the master for the topic's type until it is advertised or ``wait_s`` passes."""
        deadline = time.monotonic() + wait_s
        while not (rospy.is_shutdown() or self._closed):
            try:
                advertised = advertised_type(self.topic)
            except (OSError, rospy.ROSException, xmlrpc.client.Error):
                advertised = None
            if advertised is not None:
                try:
                    kind = image_topic_type(advertised)
                except ValueError as exc:
                    rospy.logerr('%s %s: no image will be read from it', self.description, exc)
                    return
                if kind != self.message_type:
                    self._subscribe(kind)
                rospy.loginfo('%s is advertised as %s: reading it as such', self.description, kind)
                return
            left_s = deadline - time.monotonic()
            if left_s <= 0:
                rospy.logwarn('%s: nobody advertised it in %.0f s; reading it as %s (for a CompressedImage '
                              'publisher that comes later, give compressed:%s)',
                              self.description, wait_s, IMAGE_TYPE, self.topic)
                return
            rospy.loginfo_throttle(WAITING_LOG_PERIOD_S, 'waiting for %s to be advertised (%.0f s left)'
                                   % (self.description, left_s))
            time.sleep(LOOK_PERIOD_S)

    def _reject(self, why):
        self.rejections.tick()
        self.last_rejection = why
        rospy.logwarn_throttle(WARN_PERIOD_S, 'dropping image from %s: %s (%d dropped so far)'
                               % (self.description, why, self.rejections.count))

    def _on_image(self, msg):
        try:
            full = compressed_to_bgr(msg) if isinstance(msg, CompressedImage) else to_bgr(self._bridge, msg)
            image = crop(full, self.roi)
        except (TopicImageError, SourceError) as exc:
            self._reject(str(exc))
            return
        frame_id = msg.header.frame_id or None
        if frame_id is not None and frame_id_problem(frame_id):
            # Its landmarks go out in the frame_id parameter's frame instead (TF refuses such ids).
            rospy.logwarn_throttle(WARN_PERIOD_S, 'image from %s: %s; using the frame_id parameter'
                                   % (self.description, frame_id_problem(frame_id)))
            frame_id = None
        stamp = msg.header.stamp.to_sec() if msg.header.stamp and not msg.header.stamp.is_zero() else time.time()
        with self._cond:
            if self._frame is not None:
                self.dropped += 1
            self._frame = Frame(image, self.frames_read, stamp, stamp, frame_id, crop_region(full.shape, self.roi))
            self.frames_read += 1
            self._cond.notify_all()

    def get(self, timeout_s=1.0):
        with self._cond:
            if self._frame is None:
                self._cond.wait(timeout_s)
            frame, self._frame = self._frame, None
            return frame

    def close(self):
        with self._sub_lock:
            self._closed = True
            self._sub.unregister()
