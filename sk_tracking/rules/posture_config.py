"""The posture_control node's parameters: the raised-limb ratios and the debounce."""

import collections
from typing import Any, Callable

from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.rules.body import HeldGesture, PostureRules

#: The posture_control node's parameters.
POSTURE_PARAMETERS = Declaration('posture_control.py', [
    Parameter('arm_ratio_max', 'number', 1.0, 'an arm is raised when its ratio is below this (manual: 1)',
              minimum=0.0, above=True),
    Parameter('leg_ratio_max', 'number', 2.0, 'a leg is raised when its ratio is between 0 and this (manual: 2)',
              minimum=0.0, above=True),
    Parameter('min_visibility', 'number', 0.5, "every landmark a limb uses must be at least this visible",
              minimum=0.0, maximum=1.0),
    Parameter('hold_frames', 'integer', 3, 'consecutive frames a limb must be raised before it counts', minimum=1),
], 'raised limbs on H_Topic -> LEFT, RIGHT, GO, BACK on gesture')

PostureConfig = collections.namedtuple('PostureConfig', ['rules', 'held'])
PostureConfig.__doc__ = """The posture_control node's settings: its PostureRules and its HeldGesture debounce."""


def posture_config(lookup: Callable[[str], Any]) -> PostureConfig:
    """The posture_control node's settings (:data:`POSTURE_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value.
    """
    v = POSTURE_PARAMETERS.read(lookup)
    return PostureConfig(rules=PostureRules(v.arm_ratio_max, v.leg_ratio_max, v.min_visibility),
                         held=HeldGesture(v.hold_frames))
