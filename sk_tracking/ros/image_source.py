"""A frame source fed by a sensor_msgs/Image topic, keeping only the newest image."""

import threading
import time

import rospy
from sensor_msgs.msg import Image

from sk_tracking.perception.sources import Frame, crop, parse_roi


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
        self.error = None
        self.ended = False
        self._sub = rospy.Subscriber(topic, Image, self._on_image, queue_size=1, buff_size=2 ** 24)

    def _on_image(self, msg):
        try:
            image = self._bridge.imgmsg_to_cv2(msg, desired_encoding='bgr8')
        except Exception as exc:  # cv_bridge raises CvBridgeError and TypeError alike
            rospy.logwarn_throttle(5.0, 'dropping image from %s: %s' % (self.description, exc))
            return
        stamp = msg.header.stamp.to_sec() if msg.header.stamp and not msg.header.stamp.is_zero() else time.time()
        with self._cond:
            if self._frame is not None:
                self.dropped += 1
            self._frame = Frame(crop(image, self.roi), self.frames_read, stamp, stamp, msg.header.frame_id or None)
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
