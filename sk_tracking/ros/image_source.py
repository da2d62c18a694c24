"""A frame source fed by a sensor_msgs/Image topic, keeping only the newest image.

Every image goes through :func:`to_bgr` first: one whose fields do not describe a
usable image (:func:`sk_tracking.perception.image_message.image_message_problem`: a 0
width, an encoding cv_bridge cannot turn into bgr8, a step or data length that does not
match, a huge size), that cv_bridge still refuses, or that the roi misses, is dropped,
logged throttled and counted (``rejected``, on the perception status in /diagnostics):
no message ends a node (issue #26).
"""

import threading
import time

import rospy
from sensor_msgs.msg import Image

from sk_tracking.core.health import EventRate
from sk_tracking.core.names import frame_id_problem
from sk_tracking.perception.image_message import image_message_problem
from sk_tracking.perception.sources import Frame, SourceError, crop, parse_roi

#: Seconds between two warnings about dropped images.
WARN_PERIOD_S = 5.0


class ImageMessageError(ValueError):
    """An Image message that cannot be used; the message says why."""


def to_bgr(bridge, msg):
    """The message's pixels as an (h, w, 3) uint8 BGR array.

    Args:
        bridge: a cv_bridge.CvBridge.
        msg: a sensor_msgs/Image (any fields: it comes from the network).

    Raises:
        ImageMessageError: naming what is wrong with the message.
    """
    problem = image_message_problem(msg.width, msg.height, msg.encoding, msg.step, len(msg.data))
    if problem:
        raise ImageMessageError(problem)
    try:
        image = bridge.imgmsg_to_cv2(msg, desired_encoding='bgr8')
    except Exception as exc:  # cv_bridge raises CvBridgeError, TypeError, ValueError alike
        raise ImageMessageError('cv_bridge: %s' % exc) from None
    if getattr(image, 'ndim', 0) != 3 or image.shape[2] != 3 or image.dtype.name != 'uint8' or not image.size:
        raise ImageMessageError('cv_bridge gave %r, not a bgr8 image' % (getattr(image, 'shape', None),))
    return image


class ImageTopicSource:
    """Subscribes to an image topic; ``get()`` returns the newest frame not yet taken.

    The subscription uses queue_size=1 and a large buff_size, so frames that arrive while
    MediaPipe is busy replace each other instead of queueing.

    Args:
        topic: the sensor_msgs/Image topic (relative names resolve in the node's namespace).
        roi: optional (x, y, w, h) crop.
    """

    live = True

    def __init__(self, topic, roi=None):
        from cv_bridge import CvBridge
        self.description = 'image topic %s' % rospy.resolve_name(topic)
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
        self._sub = rospy.Subscriber(topic, Image, self._on_image, queue_size=1, buff_size=2 ** 24)

    def _reject(self, why):
        self.rejections.tick()
        self.last_rejection = why
        rospy.logwarn_throttle(WARN_PERIOD_S, 'dropping image from %s: %s (%d dropped so far)'
                               % (self.description, why, self.rejections.count))

    def _on_image(self, msg):
        try:
            image = crop(to_bgr(self._bridge, msg), self.roi)
        except (ImageMessageError, SourceError) as exc:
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
            self._frame = Frame(image, self.frames_read, stamp, stamp, frame_id)
            self.frames_read += 1
            self._cond.notify_all()

    def get(self, timeout_s=1.0):
        with self._cond:
            if self._frame is None:
                self._cond.wait(timeout_s)
            frame, self._frame = self._frame, None
            return frame

    def close(self):
        self._sub.unregister()
