"""The one safety layer of everything that moves: hard limits per kind of device, and the
guards that stand between a node's decisions and its command topic.

Every node that commands motion builds its output through this module:

* :data:`DEVICE_LIMITS` — per kind of device, the hard maxima (speeds, joint limits) that
  no configuration exceeds; :data:`TIMING_LIMITS` — the bounds of the timing settings
  every guard shares (watchdog timeout, rate, stop repeats, wall-clock backstop).
  :func:`guard_settings` reads a mover's safety parameters against both, so a bad value
  (NaN, infinity, a negative number, one past its hard maximum) ends the node naming it.
The guards themselves are in :mod:`sk_tracking.control.guards`:

* :class:`~sk_tracking.control.guards.VelocityGuard` — for velocity commands (a base, a fall sway, an rc-car, a
  gimbal, a drone): a watchdog on the input, a rate cap, the speed limits (and optional
  acceleration ramps), zeros repeated ``stop_repeats`` times after motion, and a
  wall-clock backstop, so a stalled ``/clock`` cannot keep anything moving.
* :class:`~sk_tracking.control.guards.TargetGuard` — for position targets (a pan-tilt, an arm): targets inside the
  joint limits, never faster than the joint speed limit, held (not changed) when the
  input goes quiet.

Time: the guards take ``clock`` (ROS time in video time, else the monotonic clock) and
``wall_clock`` (always monotonic). A clock that runs backwards (a bag looping, a replay
restarted) counts as "input lost": the command stops and the rate cap starts again at the
new time instead of waiting for the old one (:func:`clock_went_back`). A stamp in the
future is treated as now (:func:`effective_stamp`). The ROS side
(:mod:`sk_tracking.ros.guard`) ticks a guard from a wall-clock thread — never a rospy
Timer, whose thread dies when ``/clock`` goes back — and sends the last zero on shutdown
without waiting on ROS time.
"""

import math

from sk_tracking.control.watchdog import BACKWARD_TOLERANCE_S
from sk_tracking.core.config_files import brief
from sk_tracking.core.params import ParameterError

#: Hard maxima per kind of device (exclusive lower bound 0), fixed in code with reasons.
DEVICE_LIMITS = {
    # A mobile base: the report's Summit XL tops out at 3 m/s; no base here turns faster
    # than about 4 rad/s (the Husky: 2). A fall sway drives the same base.
    'base': {'linear_mps': 3.0, 'angular_radps': 4.0},
    # The Robomaster-style rc-car: about 3.5 m/s flat out; 2 m/s indoors is already fast.
    'rccar': {'linear_mps': 2.0, 'angular_radps': 4.0},
    # Small camera drones (the thesis's Tello) are limited to about 8 m/s by their own
    # firmware; indoors, by hand signs, 2 m/s and half a turn a second are the ceiling.
    'drone': {'linear_mps': 2.0, 'angular_radps': 3.0, 'height_m': 10.0},
    # A camera gimbal: hobby gimbals slew at 3-5 rad/s at most.
    'gimbal': {'angular_radps': 5.0},
    # A servo pan-tilt: hobby servos reach about 5 rad/s (0.1 s per 60 degrees = 10.5
    # rad/s unloaded; half that under a camera), and turn at most half a circle each way.
    'pan_tilt': {'joint_speed_radps': 5.0, 'joint_position_rad': math.pi},
    # The xArm6 (the arm manual's robot): joint speed limit 180 deg/s, joints within
    # +-360 deg at most.
    'arm': {'joint_speed_radps': math.pi, 'joint_position_rad': 2.0 * math.pi},
}

#: Bounds (lowest, highest) of the timing settings of every guard; a lowest bound of 0 is
#: exclusive. The same as robot control's (control/limits.py), which is one of them.
TIMING_LIMITS = {
    # The longest anything moves on after its last input: 2 s is 20 frames at the
    # slowest camera, and 6 m driven blind at the base's top speed.
    'timeout_s': (0.0, 2.0),
    # Below 1 Hz a device driver's own command timeout starves; above 100 Hz a command
    # topic only loads every subscriber.
    'rate_hz': (1.0, 100.0),
    # Zeros sent after a stop: 20 is a second at 20 Hz; more keeps the topic busy long
    # after the stop, so a multiplexer never hands it to another source.
    'stop_repeats': (1, 20),
    # The wall-clock backstop: no input for this long in wall time stops the device
    # whatever /clock does. Robot control's must not be shorter than the video-time
    # publisher's own wait for a slow node (10 s by default, at most 600 s).
    'sync_timeout_s': (0.0, 600.0),
}

#: The defaults of the timing settings of a mover that is not part of a video-time
#: lockstep (everything but robot control, whose backstop defaults to 10 s).
DEFAULT_TIMING = {'timeout_s': 0.5, 'rate_hz': 20.0, 'stop_repeats': 3, 'sync_timeout_s': 2.0}

#: How far ahead of the clock an input's stamp may be and still be taken as its time:
#: /clock and the input travel on different connections, so the input may overtake the
#: clock message of its own frame by a little. Further ahead it is treated as now.
FUTURE_TOLERANCE_S = BACKWARD_TOLERANCE_S

#: Spacing tolerance of the rate cap, as a fraction of one period: absorbs the float
#: error of clock arithmetic without letting the rate exceed rate_hz by more than 1 %.
PERIOD_TOLERANCE = 0.01

#: A stop (moving -> zero) skips the rate cap, so it never waits for the period, but at
#: most once per this interval: a flood of alternating inputs still gets no more than
#: rate_hz + 1 commands a second.
URGENT_STOP_INTERVAL_S = 1.0


class SafetyError(ParameterError):
    """A safety setting is out of its hard bounds. The message names the setting."""


def _bound_message(name, value, low, high):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return 'parameter %s must be a finite number, got %s' % (name, brief(value))
    if value > high or (value <= low if low == 0 else value < low):
        return 'parameter %s must be in %s%g, %g], got %g' % (name, '(' if low == 0 else '[', low, high, value)
    return None


def check_bounded(name, value, low, high):
    """``value`` as a float when it is a finite number in the bounds (a ``low`` of 0 is exclusive).

    Raises:
        SafetyError: naming ``name``: NaN, infinity, not a number, or out of bounds.
    """
    message = _bound_message(name, value, low, high)
    if message:
        raise SafetyError(message)
    return float(value)


def device_maximum(kind, quantity):
    """The hard maximum of ``quantity`` (e.g. 'linear_mps') for a device ``kind``."""
    try:
        return DEVICE_LIMITS[kind][quantity]
    except KeyError:
        raise SafetyError('no hard limit %s for a %s' % (quantity, kind)) from None


def check_timing(name, value):
    """A timing setting (:data:`TIMING_LIMITS`) checked; ``stop_repeats`` as an int."""
    low, high = TIMING_LIMITS[name]
    number = check_bounded(name, value, low, high)
    if name == 'stop_repeats':
        if number != int(number):
            raise SafetyError('parameter stop_repeats must be a whole number, got %s' % brief(value))
        return int(number)
    return number


def guard_settings(params, defaults=None, prefix=''):
    """The timing settings of a mover read through ``params`` (a :class:`Params`).

    Args:
        params: the node's typed parameter reader.
        defaults: overrides of :data:`DEFAULT_TIMING` for this mover.
        prefix: prepended to each parameter name (for a node with two guards).

    Returns:
        dict with timeout_s, rate_hz, stop_repeats and sync_timeout_s.

    Raises:
        SafetyError: a value outside :data:`TIMING_LIMITS`, naming the parameter.
    """
    values = dict(DEFAULT_TIMING, **(defaults or {}))
    out = {}
    for name, default in values.items():
        raw = params.raw(prefix + name, default)
        low, high = TIMING_LIMITS[name]
        message = _bound_message(prefix + name, raw, low, high)
        if message:
            raise SafetyError(message)
        out[name] = check_timing(name, raw)
    return out


def speed_setting(params, name, default, kind, quantity):
    """A speed parameter bounded by its device's hard maximum: a finite number in (0, max]."""
    return check_bounded(name, params.raw(name, default), 0.0, device_maximum(kind, quantity))


def joint_limits_setting(params, names_defaults, kind):
    """Joint limits read as (lowest, highest) pairs, each finite and within the device's
    hard ``joint_position_rad``; returns the flat tuple of values in ``names_defaults`` order.

    Args:
        params: the node's :class:`Params`.
        names_defaults: ((name, default), ...), lower then upper limit of each joint.
        kind: the device kind of :data:`DEVICE_LIMITS`.

    Raises:
        SafetyError: naming the limit out of bounds, or a pair whose lower is not < upper.
    """
    reach = device_maximum(kind, 'joint_position_rad')
    values = [check_bounded(name, params.raw(name, default), -reach, reach) for name, default in names_defaults]
    for i in range(0, len(values), 2):
        if not values[i] < values[i + 1]:
            raise SafetyError('parameter %s must be < %s, got %g and %g'
                              % (names_defaults[i][0], names_defaults[i + 1][0], values[i], values[i + 1]))
    return tuple(values)


def effective_stamp(stamp_s, now_s, tolerance_s=FUTURE_TOLERANCE_S):
    """The time an input counts at: its stamp, or ``now_s`` when it has none (0) or is in
    the future by more than ``tolerance_s`` (a GO stamped an hour ahead would otherwise
    feed the watchdog for an hour)."""
    if not stamp_s or not math.isfinite(stamp_s) or stamp_s > now_s + tolerance_s:
        return now_s
    return stamp_s


def clock_went_back(now_s, last_s, tolerance_s=BACKWARD_TOLERANCE_S):
    """True when ``now_s`` is earlier than ``last_s`` by more than the tolerance."""
    return last_s is not None and now_s < last_s - tolerance_s


class Periodic:
    """Says when a period is over on a clock that may stall or run backwards.

    Args:
        period_s: the period (> 0).
    """

    def __init__(self, period_s):
        self.period_s = float(period_s)
        self._start_s = None

    def due(self, now_s):
        """True once per period (the first call starts it); a clock that went back
        starts a new period at ``now_s`` instead of waiting for the old time."""
        if self._start_s is None or now_s < self._start_s:
            self._start_s = now_s
            return False
        if now_s - self._start_s >= self.period_s:
            self._start_s = now_s
            return True
        return False
