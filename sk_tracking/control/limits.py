"""Robot control's bounds: the hard limits no configuration exceeds, the rate-limit constants,
and the rules for changing speeds and limits while it runs (live tuning).

Three layers, each inside the one before: :data:`LIMITS` (fixed in code, with reasons) >=
the configured maxima (the robot YAML or the node's parameters, read once at start) >=
the values in force, which live tuning may move anywhere below the configured maxima and
never above them (:func:`tuned_values`).
"""

import math
from typing import Any, Dict, Mapping, Optional, Tuple

from sk_tracking.control.safety import DEVICE_LIMITS, TIMING_LIMITS
from sk_tracking.core.config_files import brief
from sk_tracking.core.tuning import TuningError, check_names, finite_number

#: Hard bounds (lowest, highest) of the settings, checked by the constructor and by
#: robot_control_config. A lowest bound of 0 is exclusive (the value must be > 0). The
#: timing bounds and the speed maxima are the safety layer's (control/safety.py), the
#: same for every mover: robot control drives a 'base'.
LIMITS = {
    'timeout_s': TIMING_LIMITS['timeout_s'],
    'rate_hz': TIMING_LIMITS['rate_hz'],
    'max_linear_mps': (0.0, DEVICE_LIMITS['base']['linear_mps']),
    'max_angular_radps': (0.0, DEVICE_LIMITS['base']['angular_radps']),
    # Ramp limits: beyond these (about half a g) the ramp no longer limits anything a
    # base can do, so a larger value is a way to switch it off.
    'max_linear_accel_mps2': (0.0, 5.0),
    'max_angular_accel_radps2': (0.0, 20.0),
    'stop_repeats': TIMING_LIMITS['stop_repeats'],
    'sync_timeout_s': TIMING_LIMITS['sync_timeout_s'],
}

#: GO/BACK and LEFT/RIGHT speeds are bounded like the limits they must not exceed.
SPEED_BOUNDS = {'linear_speed_mps': LIMITS['max_linear_mps'], 'angular_speed_radps': LIMITS['max_angular_radps']}

#: What live tuning may change, each speed with the limit that caps it.
SPEED_LIMIT_OF = {'linear_speed_mps': 'max_linear_mps', 'angular_speed_radps': 'max_angular_radps'}
TUNABLE_LIMITS = ('max_linear_mps', 'max_angular_radps', 'max_linear_accel_mps2', 'max_angular_accel_radps2')
TUNABLE = tuple(SPEED_LIMIT_OF) + TUNABLE_LIMITS


def bounds_of(name: str) -> Tuple[float, float]:
    """The hard (lowest, highest) bound of a setting."""
    return SPEED_BOUNDS.get(name) or LIMITS[name]


def out_of_bounds(name: str, value: Any) -> Optional[str]:
    """Why ``value`` is not a valid ``name`` (see :data:`LIMITS`), or None when it is."""
    low, high = bounds_of(name)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return '%s must be a finite number, got %s' % (name, brief(value))
    if name == 'stop_repeats' and value != int(value):
        return 'stop_repeats must be a whole number, got %s' % brief(value)
    if value > high or (value <= low if low == 0 else value < low):
        return '%s must be in %s%g, %g], got %g' % (name, '(' if low == 0 else '[', low, high, value)
    return None


def tuned_values(current: Mapping[str, float], ceilings: Mapping[str, float],
                 changes: Mapping[str, Any]) -> Tuple[Dict[str, float], Dict[str, Tuple[float, float]]]:
    """The speeds and limits in force after a live change, and which values were clamped.

    Args:
        current: dict of every name in :data:`TUNABLE` -> the value in force.
        ceilings: dict of every name in :data:`TUNABLE_LIMITS` -> its configured maximum
            (the value robot control started with).
        changes: dict name -> requested value (a subset of :data:`TUNABLE`).

    Returns:
        (values, clamped): the new dict of every tunable value, and a dict name ->
        (requested, applied) for each value that was lowered to its ceiling. A limit is
        clamped to its configured maximum; a speed to its limit in force after the
        change; a limit lowered below a speed lowers that speed with it.

    Raises:
        TuningError: an unknown name, or a value that is not a finite number > 0
            (nothing is changed).
    """
    check_names(changes, TUNABLE)
    requested: Dict[str, float] = {}
    for name, value in changes.items():
        number = finite_number(name, value)
        if number <= 0:
            raise TuningError('%s must be > 0, got %g' % (name, number))
        requested[name] = number
    values: Dict[str, float] = dict(current)
    clamped: Dict[str, Tuple[float, float]] = {}
    for name in TUNABLE_LIMITS:
        if name in requested:
            values[name] = min(requested[name], ceilings[name])
            if values[name] < requested[name]:
                clamped[name] = (requested[name], values[name])
    for speed, limit in SPEED_LIMIT_OF.items():
        wanted = requested.get(speed, values[speed])
        values[speed] = min(wanted, values[limit])
        if speed in requested and values[speed] < wanted:
            clamped[speed] = (wanted, values[speed])
    return values, clamped
