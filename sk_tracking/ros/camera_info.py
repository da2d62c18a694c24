"""The camera model of each frame the perception nodes place people with.

Best first (README, "People in RViz"):

1. ``camera_info_url``: a calibration file, read at start-up (``perception.calibration``);
2. a sensor_msgs/CameraInfo topic: ``camera_info_topic``, or by default, for a
   ``topic:IMAGE`` or ``compressed:IMAGE`` source, the one beside the image (the image topic's namespace +
   ``camera_info``, image_transport's convention). Until a calibrated CameraInfo arrives
   (and for an uncalibrated one, K all zero), the field of view applies;
3. ``horizontal_fov_deg`` on the full input image.

A crop (``roi``) or a resize is applied to whichever model holds
(``perception.camera_model``). A CameraInfo that does not describe a camera is logged
(throttled) and dropped; a model that does not fit the frames places nobody, with a
throttled warning, rather than a person at the wrong distance.
"""

import rospy
from sensor_msgs.msg import CameraInfo

from sk_tracking.perception.camera_model import (CameraModelError, FrameIntrinsics, camera_info_topic_for,
                                                 model_from_camera_info)
from sk_tracking.perception.publisher_config import COMPRESSED_PREFIX, TOPIC_PREFIX

#: Seconds between two warnings about unusable camera models.
WARN_PERIOD_S = 5.0


def camera_info_message(model, header):
    """A sensor_msgs/CameraInfo of ``model`` (a CameraModel) with ``header``: K, D, R = I, P = [K | 0]."""
    msg = CameraInfo(header=header, width=model.width, height=model.height,
                     distortion_model=model.distortion_model)
    msg.D = list(model.distortion) or [0.0] * 5
    msg.K = model.k
    msg.R = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    msg.P = model.p
    return msg


def camera_info_topic(skeleton, source):
    """The CameraInfo topic to follow ('' for none): the parameter, else the one beside a ``topic:`` source."""
    if skeleton.calibration is not None:
        return ''
    if skeleton.camera_info_topic:
        return skeleton.camera_info_topic
    for prefix in (TOPIC_PREFIX, COMPRESSED_PREFIX):
        if isinstance(source, str) and source.strip().startswith(prefix):
            return camera_info_topic_for(rospy.resolve_name(source.strip()[len(prefix):].strip()))
    return ''


class FrameCamera:
    """Gives each frame's camera model (see the module docstring).

    Args:
        skeleton: the node's SkeletonConfig (``horizontal_fov_deg``, ``calibration``,
            ``camera_info_topic``).
        source: the ``source`` parameter's value.
    """

    def __init__(self, skeleton, source):
        self.intrinsics = FrameIntrinsics(skeleton.horizontal_fov_deg, skeleton.calibration)
        self.topic = camera_info_topic(skeleton, source)
        self._sub = None
        if skeleton.calibration is not None:
            rospy.loginfo('skeleton: camera model %s', skeleton.calibration.describe())
        elif self.topic:
            self.topic = rospy.resolve_name(self.topic)
            rospy.loginfo('skeleton: camera model from CameraInfo on %s; until one arrives, horizontal_fov_deg %g '
                          'on the full image', self.topic, skeleton.horizontal_fov_deg)
            self._sub = rospy.Subscriber(self.topic, CameraInfo, self._on_info, queue_size=1)
        else:
            rospy.loginfo('skeleton: camera model horizontal_fov_deg %g on the full input image',
                          skeleton.horizontal_fov_deg)

    def _on_info(self, msg):
        roi = (msg.roi.x_offset, msg.roi.y_offset, msg.roi.width, msg.roi.height)
        try:
            model = model_from_camera_info(msg.width, msg.height, msg.distortion_model, msg.D, msg.K,
                                           msg.binning_x, msg.binning_y, roi, origin='CameraInfo on ' + self.topic)
        except (CameraModelError, TypeError, ValueError) as exc:
            rospy.logwarn_throttle(WARN_PERIOD_S, 'dropping CameraInfo from %s: %s' % (self.topic, exc))
            return
        if model is None:
            rospy.logwarn_throttle(WARN_PERIOD_S, 'CameraInfo on %s is uncalibrated (K all zero): horizontal_fov_deg '
                                   'applies' % self.topic)
        elif model != self.intrinsics.calibration:
            rospy.loginfo('skeleton: camera model %s', model.describe())
        self.intrinsics.set_calibration(model)

    def for_frame(self, frame):
        """The CameraModel of ``frame`` (a sources.Frame), or None (logged) when the model does not fit it."""
        height, width = frame.image.shape[:2]
        try:
            return self.intrinsics.for_frame(width, height, getattr(frame, 'region', None))
        except CameraModelError as exc:
            rospy.logwarn_throttle(WARN_PERIOD_S, 'skeleton: nobody placed: %s' % exc)
            return None

    def close(self):
        if self._sub is not None:
            self._sub.unregister()
