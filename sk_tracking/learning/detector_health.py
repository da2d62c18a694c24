"""The detector node's health for /diagnostics, without ROS."""

from typing import Optional

from sk_tracking.core.health import OK, WARN, EventRate, Status, format_age
from sk_tracking.learning.detector import Detector, FrameResult


def detector_status(detector: Detector, inputs: EventRate, gestures: EventRate, dropped: int,
                    last: Optional[FrameResult], input_timeout_s: float) -> Status:
    """The detector node's health (:class:`sk_tracking.core.health.Status`) for /diagnostics.

    OK while landmarks arrive; WARN when none came for ``input_timeout_s`` (or none yet):
    the perception node is gone or stalled.

    Args:
        detector: the :class:`Detector` (its settings in force).
        inputs, gestures: ``sk_tracking.core.health.EventRate`` of the Holistic messages
            taken and the Gesture messages published.
        dropped: how many Holistic messages were dropped (malformed, wrong layout).
        last: the newest :class:`FrameResult`, or None.
        input_timeout_s: silence on the input that counts as a fault, s.
    """
    age_s = inputs.age_s()
    if age_s is None or age_s > input_timeout_s:
        level = WARN
        message = 'no landmarks yet' if age_s is None else 'no landmarks for %.1f s' % age_s
    elif last is not None and last.name:
        level, message = OK, 'recognising %s (%.2f)' % (last.name, last.probability)
    else:
        level = OK
        message = 'nothing recognised (%s)' % last.reason if last is not None and last.reason else 'nothing recognised'
    values = [('input_rate_hz', '%.1f' % inputs.rate_hz()), ('last_input_age_s', format_age(age_s)),
              ('gesture_rate_hz', '%.1f' % gestures.rate_hz()), ('dropped_messages', str(dropped)),
              ('gesture', last.name if last else ''),
              ('probability', '%.3f' % last.probability if last else ''),
              ('top_class', last.top_name if last else ''),
              ('top_probability', '%.3f' % last.top_probability if last else ''),
              ('reason', last.reason if last else ''),
              ('threshold', '%g' % detector.default_threshold),
              ('smoothing_frames', str(detector.smoother.frames))]
    return Status(level, message, values)
