"""The safety parameters every demo mover declares: guard timing, speeds, joint limits.

Built from the safety layer's hard bounds (:data:`sk_tracking.control.safety.TIMING_LIMITS`,
:data:`~sk_tracking.control.safety.DEVICE_LIMITS`), so a demo's declaration holds the same
bounds as the guard it feeds: a lowest bound of 0 is exclusive, the hard maxima inclusive.
The values come back through :meth:`sk_tracking.core.declarations.Declaration.read`.
"""

from typing import Any, Dict, Iterable, Mapping, Optional, Sequence, Tuple

from sk_tracking.control.safety import DEFAULT_TIMING, TIMING_LIMITS, device_maximum
from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.core.params import ParameterError

#: Each timing setting's unit and one line of doc.
_TIMING_DOCS = {
    'timeout_s': ('s', 'no input for this long (ROS time): stop'),
    'rate_hz': ('Hz', 'most commands a second'),
    'stop_repeats': ('', 'zeros sent after a stop'),
    'sync_timeout_s': ('s', 'no input for this long in wall time: stop, whatever /clock does'),
}

#: The unit of each device quantity of DEVICE_LIMITS.
_UNITS = {'linear_mps': 'm/s', 'angular_radps': 'rad/s', 'joint_speed_radps': 'rad/s', 'height_m': 'm',
          'joint_position_rad': 'rad'}


def timing_parameters(defaults: Optional[Mapping[str, float]] = None,
                      names: Iterable[str] = tuple(DEFAULT_TIMING)) -> Declaration:
    """The guard's timing settings a mover declares, within :data:`TIMING_LIMITS`.

    Args:
        defaults: this mover's overrides of :data:`DEFAULT_TIMING`.
        names: the settings its guard takes (a :class:`TargetGuard` has no ``stop_repeats``).
    """
    values = dict(DEFAULT_TIMING, **(defaults or {}))
    out = []
    for name in names:
        low, high = TIMING_LIMITS[name]
        unit, doc = _TIMING_DOCS[name]
        kind = 'integer' if name == 'stop_repeats' else 'number'
        default = int(values[name]) if kind == 'integer' else float(values[name])
        out.append(Parameter(name, kind, default, doc, minimum=low, maximum=high, above=low == 0, unit=unit))
    return Declaration('guard timing', out)


def timing_values(values: Mapping[str, Any]) -> Dict[str, Any]:
    """The guard's keyword arguments (``timeout_s`` ...) among a node's read values."""
    return {name: values[name] for name in DEFAULT_TIMING if name in values}


def device_parameter(name: str, default: float, kind: str, quantity: str, doc: str,
                     tunable: bool = False) -> Parameter:
    """A speed (or height) in (0, the device's hard maximum], as the safety layer bounds it.

    Args:
        name: the parameter's name.
        default: its default.
        kind: the device kind of :data:`DEVICE_LIMITS` ('drone', 'pan_tilt', ...).
        quantity: the quantity bounded ('linear_mps', 'joint_speed_radps', ...).
        doc: one line for the docs.
        tunable: dynamic_reconfigure may change it.
    """
    return Parameter(name, 'number', default, doc, minimum=0.0, above=True, maximum=device_maximum(kind, quantity),
                     unit=_UNITS[quantity], tunable=tunable)


def joint_limit_parameters(kind: str, names_defaults: Sequence[Tuple[str, float]], doc: str) -> Tuple[Parameter, ...]:
    """Joint limits, each within +-the device's hard ``joint_position_rad``.

    Args:
        kind: the device kind of :data:`DEVICE_LIMITS`.
        names_defaults: ((name, default), ...), lower then upper limit of each joint.
        doc: whose joints they are ("the pan-tilt's"): a limit ``pan_min`` reads
            "the pan-tilt's lowest pan angle".
    """
    reach = device_maximum(kind, 'joint_position_rad')
    ends = {'min': 'lowest', 'max': 'highest'}
    return tuple(Parameter(name, 'number', default, '%s %s %s angle' % (doc, ends[name.rsplit('_', 1)[1]],
                                                                       name.rsplit('_', 1)[0]),
                           minimum=-reach, maximum=reach, unit='rad') for name, default in names_defaults)


def ordered_limits(values: Mapping[str, Any], names: Sequence[str]) -> Tuple[float, ...]:
    """The limits in ``names`` order (lower, upper, lower, upper, ...), each pair lower < upper.

    Raises:
        ParameterError: naming the lower limit of a pair that is not below its upper one.
    """
    limits = tuple(float(values[name]) for name in names)
    for i in range(0, len(limits), 2):
        if not limits[i] < limits[i + 1]:
            raise ParameterError('parameter %s must be < %s, got %g and %g'
                                 % (names[i], names[i + 1], limits[i], limits[i + 1]))
    return limits
