"""Conversion between library values and sk_tracking messages."""

import rospy

from sk_tracking.msg import Holistic
from sk_tracking.perception.layout import Layout, LayoutError


def to_holistic(layout, detection, stamp, frame_id='camera', name=''):
    """Builds a Holistic message from a perception Detection (None: nobody, all absent).

    Args:
        layout: the Layout the message carries.
        detection: a ``perception.Detection``, or None for a frame without landmarks.
        stamp: rospy.Time of the frame's capture.
        width, height: taken from the detection.
    """
    msg = Holistic()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    landmarks = detection.landmarks if detection is not None else {}
    h_key, present = layout.pack(landmarks)
    msg.H_Key = h_key.tolist()
    msg.present = present
    msg.parts = list(layout.parts)
    msg.Name = name
    if detection is not None:
        msg.width, msg.height = detection.width, detection.height
    return msg


class HolisticReader:
    """Turns incoming Holistic messages into per-part arrays, dropping malformed ones.

    A consumer keeps one reader; it caches the layout for the message's parts and
    checks every message against it.

    Args:
        required_parts: parts the consumer needs in the message (absent is fine; missing
            from ``parts`` is not).
    """

    def __init__(self, required_parts=()):
        self.required_parts = tuple(required_parts)
        self._layouts = {}

    def read(self, msg):
        """Returns (layout, landmarks dict part -> array or None).

        Raises:
            LayoutError: naming what is wrong (unknown part, wrong length, NaN, flags,
                a value outside the range a real detection has, a zero-filled part
                flagged present; see ``Layout.check_ranges``).
        """
        parts = tuple(msg.parts)
        layout = self._layouts.get(parts)
        if layout is None:
            layout = Layout(parts)  # raises on unknown or repeated parts
            self._layouts[parts] = layout
        missing = [p for p in self.required_parts if p not in parts]
        if missing:
            raise LayoutError('message carries %s, but %s is required'
                              % (','.join(parts), ','.join(missing)))
        landmarks = layout.unpack(msg.H_Key, list(msg.present))
        layout.check_ranges(landmarks)
        return layout, landmarks

    def read_or_warn(self, msg, topic=''):
        """Like :meth:`read`, but logs a throttled warning and returns None on bad input."""
        try:
            return self.read(msg)
        except LayoutError as exc:
            rospy.logwarn_throttle(5.0, 'dropping malformed Holistic message%s: %s'
                                   % (' on ' + topic if topic else '', exc))
            return None
