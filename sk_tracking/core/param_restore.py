"""Putting a global parameter back when the launch that set it ends (``/use_sim_time``).

A launch file that sets ``/use_sim_time`` leaves it set on a master that outlives it: the
next ``rostopic echo`` then waits for a ``/clock`` nobody publishes. roslaunch sets every
parameter before it starts the first node, so a node of the launch cannot read what was
there before; the launch records it while roslaunch reads the file instead (a
``<param command=...>``, run before any parameter is set), and a node of the launch puts
it back on shutdown. This module is that bookkeeping, without ROS:

- :func:`encode_saved` / :func:`decode_saved`: the recorded value as one line of text
  (``unset``, ``value:`` and its JSON, or ``unknown`` for a value JSON cannot carry, which
  is then never overwritten), which is what a command parameter can carry;
- :func:`restore_config`: the restoring node's parameters (``previous``, ``value``);
- :func:`restore_action`: what to do at the end, given what was there before, what the
  launch set and what is there now.

The value is put back only while the parameter still holds what this launch set: when it
holds anything else (another launch that ended first put its own previous value back, a
user changed it), the change is someone else's and stays. So two launches that set the
same value and end in either order leave the parameter as it was before both.
"""

import json
import math
from collections import namedtuple

from typing import Any, Optional, Tuple

from sk_tracking.core.declarations import REQUIRED, Declaration, Lookup, Parameter
from sk_tracking.core.params import ParameterError

__all__ = ['UNSET', 'UNKNOWN', 'Saved', 'encode_saved', 'decode_saved', 'restore_action', 'restore_config',
           'KEEP', 'DELETE', 'SET', 'RESTORE_PARAMETERS']

#: The text of a parameter that was not set.
UNSET = 'unset'
#: The text of a value JSON cannot carry (an XML-RPC date or binary): it is left alone.
UNKNOWN = 'unknown'
_VALUE = 'value:'

#: What :func:`restore_action` asks for.
KEEP, DELETE, SET = 'keep', 'delete', 'set'

#: A recorded parameter: ``present`` false when it was not set (``value`` None then), None
#: when its value could not be recorded.
Saved = namedtuple('Saved', 'present value')


def _finite(value: Any) -> bool:
    """True when ``value`` is made of JSON's types only, with finite numbers."""
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return True
    if isinstance(value, (int, float)):
        return math.isfinite(value)
    if isinstance(value, list):
        return all(_finite(v) for v in value)
    if isinstance(value, dict):
        return all(isinstance(k, str) and _finite(v) for k, v in value.items())
    return False


def encode_saved(present: bool, value: Any = None) -> str:
    """One line of text for a parameter's value (``present`` false: it was not set;
    ``unknown`` for a value JSON cannot carry exactly: a date, bytes, a non-finite number)."""
    if not present:
        return UNSET
    if not _finite(value):
        return UNKNOWN
    return _VALUE + json.dumps(value, separators=(',', ':'))


def decode_saved(text: Any, name: str = 'previous') -> Saved:
    """The :class:`Saved` value of :func:`encode_saved`'s text.

    Args:
        text: the recorded line (surrounding white space is ignored).
        name: the parameter that carried it, for the error message.

    Raises:
        ParameterError: naming ``name``, for anything :func:`encode_saved` does not write.
    """
    if not isinstance(text, str):
        raise ParameterError('parameter %s must be a string (unset or value:JSON), got %r' % (name, text))
    line = text.strip()
    if line == UNSET:
        return Saved(False, None)
    if line == UNKNOWN:
        return Saved(None, None)
    if line.startswith(_VALUE):
        try:
            value = json.loads(line[len(_VALUE):], parse_constant=_refuse_constant)
        except (ValueError, RecursionError) as err:
            raise ParameterError('parameter %s: value: is not JSON (%s)' % (name, err)) from None
        if not _finite(value):
            raise ParameterError('parameter %s: value: holds a value a parameter cannot be' % name)
        return Saved(True, value)
    raise ParameterError("parameter %s must be 'unset', 'unknown' or 'value:' and JSON, got %r" % (name, line[:80]))


def _refuse_constant(word: str) -> None:
    raise ValueError('%s is not a finite number' % word)


def _same(a: Any, b: Any) -> bool:
    """Equal values of equal JSON kinds (true is not 1 here)."""
    return type(a) is type(b) and a == b if isinstance(a, bool) or isinstance(b, bool) else a == b


def restore_action(previous: Saved, launched: Any, current: Saved) -> Tuple[str, Optional[Any]]:
    """What to do with the parameter when the launch ends.

    Args:
        previous: :class:`Saved`, what it held before the launch.
        launched: the value the launch set.
        current: :class:`Saved`, what it holds now.

    Returns:
        ``(action, value)``: ``(KEEP, None)`` when it no longer holds ``launched`` (someone
        else's change, or already put back) or its old value is unknown, ``(DELETE, None)``
        when it was not set before, else ``(SET, previous.value)``.
    """
    if not current.present or not _same(current.value, launched) or previous.present is None:
        return KEEP, None
    if not previous.present:
        return DELETE, None
    return SET, previous.value


#: The restoring node's parameters, both set by launch/sim_time.launch.
RESTORE_PARAMETERS = Declaration('sim_time_restore', [
    Parameter('previous', 'value', REQUIRED, 'what /use_sim_time held before the launch (unset or value:JSON), '
              'recorded while roslaunch read the file'),
    Parameter('value', 'flag', REQUIRED, 'what the launch set /use_sim_time to'),
], 'puts /use_sim_time back when its launch ends (launch/sim_time.launch starts it)')


def restore_config(lookup: Lookup) -> Tuple[Saved, bool]:
    """The restoring node's parameters (:data:`RESTORE_PARAMETERS`): ``(previous, value)``.

    Args:
        lookup: ``name -> value or MISSING`` (the node's private parameters).

    Returns:
        ``previous`` (:class:`Saved`, from ``previous``: the launch's recorded line) and
        ``value`` (bool, ``value``: what the launch set ``/use_sim_time`` to).

    Raises:
        ParameterError: naming ``previous`` or ``value`` (both are needed).
    """
    v = RESTORE_PARAMETERS.read(lookup)
    return decode_saved(v.previous), v.value
