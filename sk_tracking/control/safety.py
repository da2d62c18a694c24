"""The one safety layer of everything that moves: hard limits per kind of device, and the
guards that stand between a node's decisions and its command topic.

Every node that commands motion builds its output through this module:

* :data:`DEVICE_LIMITS` — per kind of device, the hard maxima (speeds, joint limits) that
  no configuration exceeds; :data:`TIMING_LIMITS` — the bounds of the timing settings
  every guard shares (watchdog timeout, rate, stop repeats, wall-clock backstop).
  :func:`timing_parameters`, :func:`speed_parameter` and :func:`joint_limit_parameters`
  declare a mover's safety parameters against both (:mod:`sk_tracking.core.declarations`),
  so a bad value (NaN, infinity, a negative number, one past its hard maximum) ends the
  node naming it; :func:`guard_settings`, :func:`speed_setting` and
  :func:`joint_limits_setting` read them for a mover not on a declaration yet.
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
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

from sk_tracking.control.watchdog import BACKWARD_TOLERANCE_S
from sk_tracking.core.config_files import brief
from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.core.params import MISSING, ParameterError, Params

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


def _bound_message(name: str, value: Any, low: float, high: float) -> Optional[str]:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return 'parameter %s must be a finite number, got %s' % (name, brief(value))
    if value > high or (value <= low if low == 0 else value < low):
        return 'parameter %s must be in %s%g, %g], got %g' % (name, '(' if low == 0 else '[', low, high, value)
    return None


def check_bounded(name: str, value: Any, low: float, high: float) -> float:
    """``value`` as a float when it is a finite number in the bounds (a ``low`` of 0 is exclusive).

    Raises:
        SafetyError: naming ``name``: NaN, infinity, not a number, or out of bounds.
    """
    message = _bound_message(name, value, low, high)
    if message:
        raise SafetyError(message)
    return float(value)


def device_maximum(kind: str, quantity: str) -> float:
    """The hard maximum of ``quantity`` (e.g. 'linear_mps') for a device ``kind``."""
    try:
        return DEVICE_LIMITS[kind][quantity]
    except KeyError:
        raise SafetyError('no hard limit %s for a %s' % (quantity, kind)) from None


def check_timing(name: str, value: Any) -> Any:
    """A timing setting (:data:`TIMING_LIMITS`) checked; ``stop_repeats`` as an int."""
    low, high = TIMING_LIMITS[name]
    number = check_bounded(name, value, low, high)
    if name == 'stop_repeats':
        if number != int(number):
            raise SafetyError('parameter stop_repeats must be a whole number, got %s' % brief(value))
        return int(number)
    return number


#: One line on each timing setting, for the docs' tables.
TIMING_DOCS = {
    'timeout_s': 'no input this long: the device stops (the watchdog)',
    'rate_hz': 'the highest command rate, and the rate of the repeats',
    'stop_repeats': 'zero commands sent after a motion ends',
    'sync_timeout_s': 'no input this long in wall time stops the device, whatever /clock does',
}
_TIMING_UNITS = {'timeout_s': 's', 'rate_hz': 'Hz', 'stop_repeats': '', 'sync_timeout_s': 's'}


def timing_parameters(defaults: Optional[Mapping[str, float]] = None, prefix: str = '') -> Declaration:
    """The declaration of a mover's timing settings, bounded by :data:`TIMING_LIMITS`.

    A mover combines it into its own declaration (:meth:`Declaration.combine`).

    Args:
        defaults: overrides of :data:`DEFAULT_TIMING` for this mover.
        prefix: prepended to each parameter name (for a node with two guards).
    """
    values = dict(DEFAULT_TIMING, **(defaults or {}))
    parameters = []
    for name, default in values.items():
        low, high = TIMING_LIMITS[name]
        kind = 'integer' if name == 'stop_repeats' else 'number'
        parameters.append(Parameter(prefix + name, kind, default, TIMING_DOCS[name], minimum=low, maximum=high,
                                    above=low == 0, unit=_TIMING_UNITS[name]))
    return Declaration('timing', parameters)


def speed_parameter(name: str, default: float, kind: str, quantity: str, doc: str, unit: str = '',
                    tunable: bool = False) -> Parameter:
    """A speed parameter in (0, its device's hard maximum] (:data:`DEVICE_LIMITS`).

    Raises:
        SafetyError: no such hard limit for the device.
    """
    return Parameter(name, 'number', default, doc, minimum=0.0, maximum=device_maximum(kind, quantity),
                     above=True, unit=unit, tunable=tunable)


def joint_limit_parameters(names_defaults: Sequence[Tuple[str, float]], kind: str) -> List[Parameter]:
    """Joint limits, lower then upper of each joint, each within the device's hard
    ``joint_position_rad`` (the order of a pair is :func:`check_joint_order`'s)."""
    reach = device_maximum(kind, 'joint_position_rad')
    return [Parameter(name, 'number', default, '%s limit of the %s joint' % (('lower', 'upper')[i % 2],
                                                                          name.rsplit('_', 1)[0]),
                      minimum=-reach, maximum=reach, unit='rad')
            for i, (name, default) in enumerate(names_defaults)]


def check_joint_order(values: Mapping[str, float], names: Sequence[str]) -> None:
    """Each (lower, upper) pair of ``names`` in order.

    Raises:
        SafetyError: naming a pair whose lower is not < upper.
    """
    for low, high in zip(names[::2], names[1::2]):
        if not values[low] < values[high]:
            raise SafetyError('parameter %s must be < %s, got %g and %g' % (low, high, values[low], values[high]))


def _read(parameters: Sequence[Parameter], params: Params) -> Dict[str, Any]:
    """The values of ``parameters`` through ``params``, a bad one as a :class:`SafetyError`."""
    try:
        return dict(Declaration('safety', parameters).read(lambda name: params.raw(name, MISSING)))
    except SafetyError:
        raise
    except ParameterError as exc:
        raise SafetyError(str(exc)) from None


def guard_settings(params: Params, defaults: Optional[Mapping[str, float]] = None,
                   prefix: str = '') -> Dict[str, Any]:
    """The timing settings of a mover read through ``params`` (:func:`timing_parameters`).

    Args:
        params: the node's typed parameter reader.
        defaults: overrides of :data:`DEFAULT_TIMING` for this mover.
        prefix: prepended to each parameter name (for a node with two guards).

    Returns:
        dict with timeout_s, rate_hz, stop_repeats and sync_timeout_s.

    Raises:
        SafetyError: a value outside :data:`TIMING_LIMITS`, naming the parameter.
    """
    values = _read(timing_parameters(defaults, prefix).parameters, params)
    return {name[len(prefix):]: value for name, value in values.items()}


def speed_setting(params: Params, name: str, default: float, kind: str, quantity: str) -> float:
    """A speed parameter (:func:`speed_parameter`) read through ``params``.

    Raises:
        SafetyError: naming ``name``: not a finite number in (0, the device's maximum].
    """
    return _read([speed_parameter(name, default, kind, quantity, 'a speed')], params)[name]


def joint_limits_setting(params: Params, names_defaults: Sequence[Tuple[str, float]],
                         kind: str) -> Tuple[float, ...]:
    """Joint limits (:func:`joint_limit_parameters`) read through ``params``, in order;
    returns the flat tuple of values in ``names_defaults`` order.

    Args:
        params: the node's :class:`Params`.
        names_defaults: ((name, default), ...), lower then upper limit of each joint.
        kind: the device kind of :data:`DEVICE_LIMITS`.

    Raises:
        SafetyError: naming the limit out of bounds, or a pair whose lower is not < upper.
    """
    values = _read(joint_limit_parameters(names_defaults, kind), params)
    names = [name for name, _ in names_defaults]
    check_joint_order(values, names)
    return tuple(values[name] for name in names)


def effective_stamp(stamp_s: float, now_s: float, tolerance_s: float = FUTURE_TOLERANCE_S) -> float:
    """The time an input counts at: its stamp, or ``now_s`` when it has none (0) or is in
    the future by more than ``tolerance_s`` (a GO stamped an hour ahead would otherwise
    feed the watchdog for an hour)."""
    if not stamp_s or not math.isfinite(stamp_s) or stamp_s > now_s + tolerance_s:
        return now_s
    return stamp_s


def clock_went_back(now_s: float, last_s: Optional[float], tolerance_s: float = BACKWARD_TOLERANCE_S) -> bool:
    """True when ``now_s`` is earlier than ``last_s`` by more than the tolerance."""
    return last_s is not None and now_s < last_s - tolerance_s


class Periodic:
    """Says when a period is over on a clock that may stall or run backwards.

    Args:
        period_s: the period (> 0).
    """

    def __init__(self, period_s: float):
        self.period_s = float(period_s)
        self._start_s: Optional[float] = None

    def due(self, now_s: float) -> bool:
        """True once per period (the first call starts it); a clock that went back
        starts a new period at ``now_s`` instead of waiting for the old time."""
        if self._start_s is None or now_s < self._start_s:
            self._start_s = now_s
            return False
        if now_s - self._start_s >= self.period_s:
            self._start_s = now_s
            return True
        return False
