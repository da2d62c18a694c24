"""The fingertip_trajectory node's parameters: the hand, the manual's angle rules, the drawing."""

import collections
from typing import Any, Callable

from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.rules.fingertip import FingertipTrajectory
from sk_tracking.rules.hand import HAND_CHOICES, AngleRules

#: The manual's thresholds, kept in one place (AngleRules' defaults).
_MANUAL = AngleRules()

#: The fingertip_trajectory node's parameters.
FINGERTIP_PARAMETERS = Declaration('fingertip_trajectory.py', [
    Parameter('hand', 'text', 'any', 'the hand that draws', choices=HAND_CHOICES),
    Parameter('frame_id', 'frame_id', 'camera_image', 'the frame of trajectory (normalised image coordinates)'),
    Parameter('bent_deg', 'number', _MANUAL.bent_deg, 'a finger bent more than this is bent (manual: 65)',
              minimum=0.0, maximum=180.0, unit='deg'),
    Parameter('thumb_bent_deg', 'number', _MANUAL.thumb_bent_deg, 'the thumb bent more than this is bent (manual: 53)',
              minimum=0.0, maximum=180.0, unit='deg'),
    Parameter('straight_deg', 'number', _MANUAL.straight_deg, 'a finger bent less than this is straight (manual: 49)',
              minimum=0.0, maximum=180.0, unit='deg'),
    Parameter('start_frames', 'integer', 5, '"one" must be seen in more than this many consecutive frames', minimum=0),
    Parameter('min_step_px', 'number', 5.0, 'a point closer than this to the last one is not added', minimum=0.0,
              unit='px'),
    Parameter('pause_gesture', 'text', 'two', 'the gesture that pauses drawing ("": none)'),
], '"one" held draws with the index tip, "five" clears: trajectory, trajectory_image, trajectory_state')

FingertipConfig = collections.namedtuple('FingertipConfig', ['hand', 'frame_id', 'rules', 'tracker'])
FingertipConfig.__doc__ = """The fingertip_trajectory node's settings: the hand, the Path's frame, its AngleRules
and its FingertipTrajectory."""


def fingertip_config(lookup: Callable[[str], Any]) -> FingertipConfig:
    """The fingertip_trajectory node's settings (:data:`FINGERTIP_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value.
        HandRuleError: straight_deg above a bent threshold.
    """
    v = FINGERTIP_PARAMETERS.read(lookup)
    return FingertipConfig(hand=v.hand, frame_id=v.frame_id,
                           rules=AngleRules(v.bent_deg, v.thumb_bent_deg, v.straight_deg),
                           tracker=FingertipTrajectory(v.start_frames, v.min_step_px, pause_gesture=v.pause_gesture))
