"""The fall_detector node's parameters: the fall rules, the sway and its guard."""

import collections
from typing import Any, Callable

from sk_tracking.control.safety import DEFAULT_TIMING, speed_parameter, timing_parameters
from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.rules.fall import FallDetector, Sway

#: The longest half period of the sway, s: slower is no longer a sway.
MAX_HALF_PERIOD_S = 10.0

#: The fall_detector node's parameters.
FALL_PARAMETERS = Declaration.combine('fall_detector.py', [
    Declaration('fall detector', [
        Parameter('margin_px', 'number', 120.0, 'a frame is low when the mean landmark y is within this of the bottom',
                  minimum=0.0, unit='px'),
        Parameter('tilted_deg', 'number', 35.0, 'a low frame counts only with the torso tilted more than this',
                  minimum=0.0, maximum=180.0, unit='deg'),
        Parameter('lying_deg', 'number', 60.0,
                  'a frame with the torso tilted more than this counts wherever it is (>= tilted_deg)',
                  minimum=0.0, maximum=180.0, unit='deg'),
        Parameter('min_visibility', 'number', 0.5, 'shoulders and hips less visible than this: the torso is unknown',
                  minimum=0.0, maximum=1.0),
        speed_parameter('sway_speed_mps', 0.2, 'base', 'linear_mps', 'the speed of the sway while fallen', 'm/s'),
        Parameter('sway_half_period_s', 'number', 0.2, 'the sway goes forward, then back, this long each',
                  minimum=0.0, above=True, maximum=MAX_HALF_PERIOD_S, unit='s'),
    ]),
    timing_parameters({'timeout_s': 1.0}),
], 'a fallen person on H_Topic -> an alarm on alarm and a sway on fall/cmd_vel')

FallConfig = collections.namedtuple('FallConfig', ['detector', 'sway', 'timing'])
FallConfig.__doc__ = """The fall_detector node's settings: its FallDetector, its Sway and the guard's timing
keyword arguments."""


def fall_config(lookup: Callable[[str], Any]) -> FallConfig:
    """The fall_detector node's settings (:data:`FALL_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value.
        BodyRuleError: tilted_deg above lying_deg.
    """
    v = FALL_PARAMETERS.read(lookup)
    detector = FallDetector(margin_px=v.margin_px, tilted_deg=v.tilted_deg, lying_deg=v.lying_deg,
                            min_visibility=v.min_visibility)
    return FallConfig(detector=detector, sway=Sway(v.sway_speed_mps, v.sway_half_period_s),
                      timing={name: v[name] for name in DEFAULT_TIMING})
