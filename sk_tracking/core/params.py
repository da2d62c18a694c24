"""Parameter parsing for the nodes, without rospy.

A node hands in a ``lookup(name)`` callable that returns the value of ``~name`` if set,
else the original project's global ``/name``, else :data:`MISSING`; everything here is
then plain Python and unit-tested.
"""

import math
import re
from typing import Any, Callable, Optional, Sequence, Tuple

from sk_tracking.core.config_files import brief
from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.names import frame_id_problem, topic_name_problem

MISSING = object()

#: A node's parameters: name -> the value, or :data:`MISSING` when it is not set.
Lookup = Callable[[str], Any]

class ParameterError(ConfigurationError):
    """A parameter has a value it cannot take. The message names the parameter."""


_TRUE = ('enable', 'enabled', 'true', 'yes', 'on', '1')
_FALSE = ('disable', 'disabled', 'false', 'no', 'off', '0')


def parse_enable(value: Any, name: str) -> bool:
    """Reads an on/off parameter: "enable"/"disable" as in the original launch file, or a bool.

    Raises:
        ParameterError: naming ``name`` for anything else.
    """
    if isinstance(value, bool):
        return value
    if isinstance(value, int) and value in (0, 1):
        return bool(value)
    if isinstance(value, str):
        v = value.strip().lower()
        if v in _TRUE:
            return True
        if v in _FALSE:
            return False
    raise ParameterError('parameter %s must be "enable", "disable", true or false; got %s' % (name, brief(value)))


def parse_float(value: Any, name: str, minimum: Optional[float] = None, maximum: Optional[float] = None,
                allow_inf: bool = False) -> float:
    """Reads a finite number within optional bounds, naming ``name`` when it is not one.

    Args:
        value: the parameter's value (a number, or a string such as "0.5").
        name: the parameter's name, for the message.
        minimum: the smallest value allowed, or None.
        maximum: the largest value allowed, or None.
        allow_inf: True for the rare parameter where infinity means something (say what
            in its documentation); the bounds still apply to it.

    Returns:
        The value as a float.

    Raises:
        ParameterError: naming ``name`` for a bool, a non-number, NaN, infinity (unless
            ``allow_inf``) or a value out of bounds.
    """
    if isinstance(value, bool):
        raise ParameterError('parameter %s must be a number, got %r' % (name, value))
    try:
        number = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError('parameter %s must be a number, got %s' % (name, brief(value))) from None
    if number != number:
        raise ParameterError('parameter %s must be a number, got NaN' % name)
    if math.isinf(number) and not allow_inf:
        raise ParameterError('parameter %s must be a finite number, got %g' % (name, number))
    if minimum is not None and number < minimum:
        raise ParameterError('parameter %s must be >= %g, got %g' % (name, minimum, number))
    if maximum is not None and number > maximum:
        raise ParameterError('parameter %s must be <= %g, got %g' % (name, maximum, number))
    return number


def parse_topic(value: Any, name: str, optional: bool = False) -> str:
    """Reads a ROS topic name (:func:`sk_tracking.core.names.topic_name_problem`), stripped.

    Args:
        value: the parameter's value.
        name: the parameter's name, for the message.
        optional: True when "" means "no topic" (returned as "").

    Raises:
        ParameterError: naming ``name`` for a value that is not a legal topic name.
    """
    if isinstance(value, str):
        value = value.strip()
        if optional and not value:
            return ''
    problem = topic_name_problem(value)
    if problem:
        raise ParameterError('parameter %s must name a topic: %s' % (name, problem))
    return value


def parse_topics(value: Any, name: str, optional: bool = False) -> Tuple[str, ...]:
    """Reads a list of topic names (a YAML list or a comma-separated string) as a tuple.

    Args:
        optional: True when "" (or an empty list) means no topics; else at least one.

    Raises:
        ParameterError: naming ``name`` for a value that is not such a list, or a bad name in it.
    """
    if isinstance(value, str):
        value = [t for t in (t.strip() for t in value.split(',')) if t] if value.strip() else []
    if not isinstance(value, (list, tuple)):
        raise ParameterError('parameter %s must be a list of topic names, got %s' % (name, brief(value)))
    if not value and not optional:
        raise ParameterError('parameter %s must name at least one topic' % name)
    return tuple(parse_topic(t, name) for t in value)


def parse_frame_id(value: Any, name: str) -> str:
    """Reads a TF frame id (:func:`sk_tracking.core.names.frame_id_problem`), stripped.

    Raises:
        ParameterError: naming ``name`` for a value that is not a legal frame id
            (``/camera``, ``a b``, "").
    """
    if isinstance(value, str):
        value = value.strip()
    problem = frame_id_problem(value)
    if problem:
        raise ParameterError('parameter %s must name a TF frame: %s' % (name, problem))
    return value


#: XML-RPC (how a parameter reaches the parameter server) carries 32-bit integers only.
XMLRPC_INT_RANGE = (-2 ** 31, 2 ** 31 - 1)
#: Characters XML 1.0 (so XML-RPC) cannot hold: NUL and the other C0 controls but tab and newlines.
_XML_ILLEGAL = re.compile('[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]')


def parameter_value_problem(value: Any) -> str:
    """Why ``value`` (a parameter as YAML read it) cannot reach the parameter server, or ''.

    rospy sets a node's ``_name:=value`` arguments through XML-RPC, which has no null and
    no integer beyond 32 bits and no NUL: ``_threshold:=null`` or ``_stop_repeats:=2147483648`` ended
    the node with a traceback inside ``rospy.init_node`` (issue #26).
    """
    if value is None:
        return 'null is not a parameter value'
    if isinstance(value, str) and _XML_ILLEGAL.search(value):
        return '%s holds a control character XML-RPC cannot carry' % brief(value)
    if isinstance(value, int) and not isinstance(value, bool) and \
            not XMLRPC_INT_RANGE[0] <= value <= XMLRPC_INT_RANGE[1]:
        return 'the integer %s is beyond what a parameter can hold (32 bits)' % brief(value)
    if isinstance(value, (list, tuple)):
        return next((p for p in (parameter_value_problem(v) for v in value) if p), '')
    if isinstance(value, dict):
        if not all(isinstance(k, str) and not _XML_ILLEGAL.search(k) for k in value):
            return 'a parameter dictionary needs string keys, got %s' % brief(value)
        return next((p for p in (parameter_value_problem(v) for v in value.values()) if p), '')
    return ''


class Params:
    """Typed, validated reads of a node's parameters through a ``lookup`` callable.

    Every read takes the parameter's default and raises :class:`ParameterError` naming
    the parameter when the value does not fit. Config builders of every node use it, so
    the checks and their messages are the same everywhere.

    Args:
        lookup: callable name -> value or :data:`MISSING`.
    """

    def __init__(self, lookup: Lookup) -> None:
        self._lookup = lookup

    def raw(self, name: str, default: Any) -> Any:
        """The value as given, or ``default`` when the parameter is not set."""
        value = self._lookup(name)
        return default if value is MISSING else value

    def number(self, name: str, default: Any, minimum: Optional[float] = None, maximum: Optional[float] = None,
               allow_inf: bool = False) -> float:
        """A finite float within the optional bounds (infinity too with ``allow_inf``)."""
        return parse_float(self.raw(name, default), name, minimum, maximum, allow_inf)

    def positive(self, name: str, default: Any, maximum: Optional[float] = None, allow_inf: bool = False) -> float:
        """A finite float > 0 (and <= ``maximum``; infinity too with ``allow_inf``)."""
        value = self.number(name, default, 0.0, maximum, allow_inf)
        if value <= 0:
            raise ParameterError('parameter %s must be > 0, got %g' % (name, value))
        return value

    def integer(self, name: str, default: Any, minimum: Optional[float] = None, maximum: Optional[float] = None) -> int:
        """A whole number (2 or 2.0, not 2.5, true, NaN or infinity) in [minimum, maximum]."""
        value = self.raw(name, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                or value != int(value):
            raise ParameterError('parameter %s must be a whole number, got %s' % (name, brief(value)))
        if minimum is not None and value < minimum:
            raise ParameterError('parameter %s must be a whole number >= %d, got %r' % (name, minimum, value))
        if maximum is not None and value > maximum:
            raise ParameterError('parameter %s must be a whole number <= %d, got %r' % (name, maximum, value))
        return int(value)

    def flag(self, name: str, default: Any) -> bool:
        """An on/off value (see :func:`parse_enable`)."""
        return parse_enable(self.raw(name, default), name)

    def topic(self, name: str, default: Any, optional: bool = False) -> str:
        """A legal ROS topic name (see :func:`parse_topic`; "" allowed with ``optional``)."""
        return parse_topic(self.raw(name, default), name, optional)

    def topics(self, name: str, default: Any, optional: bool = False) -> Tuple[str, ...]:
        """A tuple of legal ROS topic names (see :func:`parse_topics`)."""
        return parse_topics(self.raw(name, default), name, optional)

    def frame_id(self, name: str, default: Any) -> str:
        """A legal TF frame id (see :func:`parse_frame_id`)."""
        return parse_frame_id(self.raw(name, default), name)

    def text(self, name: str, default: Any = '', choices: Optional[Sequence[str]] = None) -> str:
        """A string, stripped, optionally one of ``choices``."""
        value = self.raw(name, default)
        if not isinstance(value, str):
            raise ParameterError('parameter %s must be a string, got %s' % (name, brief(value)))
        value = value.strip()
        if choices is not None and value not in choices:
            raise ParameterError('parameter %s must be one of %s, got %s' % (name, ', '.join(choices), brief(value)))
        return value


#: The subscriber queue of a node's input in a replay (``/use_sim_time``): a message per
#: frame, 3.3 s of frames at 30 frames/s, as many as ``rosbag play`` itself queues (its
#: ``--queue`` default), so a consumer that falls behind for a moment catches up instead
#: of dropping frames.
REPLAY_QUEUE_SIZE = 100
#: No input queue is longer: a message per frame, 33 s at 30 frames/s. A queue that grows
#: without bound only hides a consumer that never keeps up, and holds its memory.
MAX_QUEUE_SIZE = 1000


def input_queue_size(params: Params, sim_time: bool, live_default: int, name: str = 'queue_size') -> int:
    """The subscriber queue of a node's input (one message per frame), read as ``name``.

    Live (wall-clock time) the newest frame wins: a short queue, ``live_default``. In a
    replay (``sim_time``: ``rosbag play --clock``, video time) every frame counts:
    :data:`REPLAY_QUEUE_SIZE` (issue #24: with a queue of 1 the detector classified 302
    of a bag's 362 frames). Either way a whole number in [1, :data:`MAX_QUEUE_SIZE`].

    Args:
        params: the node's :class:`Params`.
        sim_time: whether the node runs with ``/use_sim_time``.
        live_default: the default in wall-clock time (>= 1).
        name: the parameter's name.

    Raises:
        ParameterError: naming ``name``.
    """
    default = REPLAY_QUEUE_SIZE if sim_time else live_default
    return params.integer(name, default, 1, MAX_QUEUE_SIZE)
