"""Robot control's bounds: the hard limits no configuration exceeds, the rate-limit constants,
and the rules for changing speeds and limits while it runs (live tuning).

Three layers, each inside the one before: :data:`LIMITS` (fixed in code, with reasons) >=
the configured maxima (the robot YAML or the node's parameters, read once at start) >=
the values in force, which live tuning may move anywhere below the configured maxima and
never above them (:func:`tuned_values`).
"""

import math

from sk_tracking.core.config_files import brief
from sk_tracking.core.tuning import TuningError, check_names, finite_number

#: Hard bounds (lowest, highest) of the settings, checked by the constructor and by
#: robot_control_config. A lowest bound of 0 is exclusive (the value must be > 0).
LIMITS = {
    # The longest a base may drive on after the last gesture. The design default is
    # 0.5 s (the report's detector runs at camera rate, a frame every 33-100 ms); 2 s is
    # already 20 frames at the slowest camera, and 6 m driven blind at the top speed below.
    'timeout_s': (0.0, 2.0),
    # Publishing rate. Below 1 Hz the repeats that keep a base driver's own command
    # timeout fed are gone; base controllers run at 50-100 Hz, so more than 100 Twists/s
    # only loads every cmd_vel topic.
    'rate_hz': (1.0, 100.0),
    # Speed limits: the Summit XL of the report tops out at 3 m/s; no base here turns
    # faster than about 4 rad/s (the Husky: 2).
    'max_linear_mps': (0.0, 3.0),
    'max_angular_radps': (0.0, 4.0),
    # Ramp limits: beyond these (about half a g) the ramp no longer limits anything a
    # base can do, so a larger value is a way to switch it off.
    'max_linear_accel_mps2': (0.0, 5.0),
    'max_angular_accel_radps2': (0.0, 20.0),
    # Zeros sent after a stop: 20 is a second at 20 Hz; more keeps the topic busy long
    # after the stop, so a mux never hands it to another source.
    'stop_repeats': (1, 20),
    # The wall-clock backstop (watchdog.Backstop): no gesture for this long in wall time
    # stops the base whatever /clock does. It must not be shorter than the video-time
    # publisher's own wall-clock wait for a slow node (its sync_timeout_s, default 10 s,
    # at most 600 s), or a slow but live simulator would stop the replay's base.
    'sync_timeout_s': (0.0, 600.0),
}

#: Spacing tolerance of the rate limit, as a fraction of one period: absorbs the float
#: error of clock arithmetic without letting the rate exceed rate_hz by more than 1 %.
PERIOD_TOLERANCE = 0.01

#: A stop (moving -> zero) skips the rate limit, so it never waits for the period, but
#: at most once per this interval: a flood of alternating gestures still gets no more
#: than rate_hz + 1 Twists a second.
URGENT_STOP_INTERVAL_S = 1.0

#: GO/BACK and LEFT/RIGHT speeds are bounded like the limits they must not exceed.
SPEED_BOUNDS = {'linear_speed_mps': LIMITS['max_linear_mps'], 'angular_speed_radps': LIMITS['max_angular_radps']}

#: What live tuning may change, each speed with the limit that caps it.
SPEED_LIMIT_OF = {'linear_speed_mps': 'max_linear_mps', 'angular_speed_radps': 'max_angular_radps'}
TUNABLE_LIMITS = ('max_linear_mps', 'max_angular_radps', 'max_linear_accel_mps2', 'max_angular_accel_radps2')
TUNABLE = tuple(SPEED_LIMIT_OF) + TUNABLE_LIMITS


def bounds_of(name):
    """The hard (lowest, highest) bound of a setting."""
    return SPEED_BOUNDS.get(name) or LIMITS[name]


def out_of_bounds(name, value):
    """Why ``value`` is not a valid ``name`` (see :data:`LIMITS`), or None when it is."""
    low, high = bounds_of(name)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return '%s must be a finite number, got %s' % (name, brief(value))
    if name == 'stop_repeats' and value != int(value):
        return 'stop_repeats must be a whole number, got %s' % brief(value)
    if value > high or (value <= low if low == 0 else value < low):
        return '%s must be in %s%g, %g], got %g' % (name, '(' if low == 0 else '[', low, high, value)
    return None


def tuned_values(current, ceilings, changes):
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
    requested = {}
    for name, value in changes.items():
        number = finite_number(name, value)
        if number <= 0:
            raise TuningError('%s must be > 0, got %g' % (name, number))
        requested[name] = number
    values, clamped = dict(current), {}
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


def step(current, target, max_delta):
    """``current`` moved towards ``target`` by at most ``max_delta``."""
    delta = target - current
    if delta > max_delta:
        return current + max_delta
    if delta < -max_delta:
        return current - max_delta
    return target


def clamp(value, limit):
    """``value`` within [-limit, limit]."""
    return max(-limit, min(limit, value))
