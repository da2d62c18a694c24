"""The claim and release gestures: rules on one person's own pose landmarks, by name.

A gesture is a rule on a (33, 4) pose array of normalised x, y, z and visibility
(MediaPipe's pose numbering, :class:`sk_tracking.perception.landmarks.Pose`), true while
the person shows it. The arbiter (:mod:`sk_tracking.people.arbiter`) holds them over
time; the action map (:mod:`sk_tracking.people.gesture_map`) and the node's parameters
(:mod:`sk_tracking.people.operator_config`) name them. Nothing here imports rospy.
"""

from typing import Callable, Dict

import numpy as np

from sk_tracking.core.errors import ConfigurationError
from sk_tracking.perception.landmarks import Pose

#: Lowest pose visibility at which a wrist or the nose counts as seen.
MIN_VISIBILITY = 0.5

#: Gestures used when neither a parameter nor the action map names one.
DEFAULT_CLAIM_GESTURE = 'both_hands_up'
DEFAULT_RELEASE_GESTURE = 'one_hand_up'

GestureRule = Callable[[np.ndarray], bool]


class OperatorError(ConfigurationError):
    """A bad operator setting (a gesture, the arbiter's times, the action map's block); the message names it."""


def _seen(pose: np.ndarray, *landmarks: int) -> bool:
    return all(pose[lm, 3] >= MIN_VISIBILITY for lm in landmarks)


def _above_head(pose: np.ndarray, wrist: int) -> bool:
    # Image y grows downwards: above the head means a smaller y than the nose.
    return _seen(pose, wrist, Pose.NOSE) and pose[wrist, 1] < pose[Pose.NOSE, 1]


def both_hands_up(pose: np.ndarray) -> bool:
    """Both wrists above the nose."""
    return _above_head(pose, Pose.LEFT_WRIST) and _above_head(pose, Pose.RIGHT_WRIST)


def one_hand_up(pose: np.ndarray) -> bool:
    """Exactly one wrist above the nose (a raised hand or a wave)."""
    return _above_head(pose, Pose.LEFT_WRIST) != _above_head(pose, Pose.RIGHT_WRIST)


def left_hand_up(pose: np.ndarray) -> bool:
    """The person's own left wrist above the nose, the right one not."""
    return _above_head(pose, Pose.LEFT_WRIST) and not _above_head(pose, Pose.RIGHT_WRIST)


def right_hand_up(pose: np.ndarray) -> bool:
    """The person's own right wrist above the nose, the left one not."""
    return _above_head(pose, Pose.RIGHT_WRIST) and not _above_head(pose, Pose.LEFT_WRIST)


def _never(pose: np.ndarray) -> bool:
    return False


#: Gesture name -> rule on a (33, 4) pose array of normalised x, y, z, visibility.
#: "none" never holds: as a release gesture it leaves only ``lost_timeout_s``.
GESTURES: Dict[str, GestureRule] = {
    'both_hands_up': both_hands_up,
    'one_hand_up': one_hand_up,
    'left_hand_up': left_hand_up,
    'right_hand_up': right_hand_up,
    'none': _never,
}


def known_gestures() -> str:
    """The gesture names, sorted and comma-separated (for messages and docs)."""
    return ', '.join(sorted(GESTURES))


def gesture_rule(name: str, parameter: str = 'gesture') -> GestureRule:
    """The rule of :data:`GESTURES` called ``name``.

    Raises:
        OperatorError: naming ``parameter`` and the known gestures.
    """
    try:
        return GESTURES[name]
    except (KeyError, TypeError):
        raise OperatorError('parameter %s must be one of %s, got %r' % (parameter, known_gestures(), name)) from None
