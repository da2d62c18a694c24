"""What a node lets change while it runs (live tuning), and the checks every change goes through.

A node that can be tuned live lists its settings as :class:`Tunable` values: name, kind,
the value in force, the lowest and highest value it accepts, and a description. The ROS
glue (``sk_tracking.ros.reconfigure``) turns the list into a dynamic_reconfigure server,
so the bounds ``dynparam`` and rqt_reconfigure show are the ones the library enforces.
The library objects (robot control, the detector, the PID) check every change again with
:func:`finite_number` / :func:`whole_number`: a server is not the only way in.
"""

import collections
import math
from typing import Any, Collection, Mapping

from sk_tracking.core.config_files import brief
from sk_tracking.core.errors import ConfigurationError

#: The kinds dynamic_reconfigure knows that the nodes use.
KINDS = ('double', 'int')

Tunable = collections.namedtuple('Tunable', ['name', 'kind', 'value', 'minimum', 'maximum', 'description'])
Tunable.__doc__ = """One setting that may change while the node runs.

Attributes:
    name: the parameter name (the node's own ``~name``, so a restart reads the same one).
    kind: ``'double'`` or ``'int'``.
    value: the value in force.
    minimum, maximum: the bounds shown to the user; the library's own checks may be
        narrower (a speed must be > 0 where the minimum shown is 0).
    description: one line for rqt_reconfigure.
"""


class TuningError(ConfigurationError):
    """A live change that cannot be applied; nothing was changed. The message names the setting."""


def finite_number(name: str, value: Any) -> float:
    """``value`` as a float, if it is a finite number (not a bool, a string, NaN or infinity).

    Raises:
        TuningError: naming ``name``.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TuningError('%s must be a number, got %s' % (name, brief(value)))
    try:
        number = float(value)
    except OverflowError:
        raise TuningError('%s must be a finite number, got %s' % (name, brief(value))) from None
    if not math.isfinite(number):
        raise TuningError('%s must be a finite number, got %s' % (name, brief(value)))
    return number


def whole_number(name: str, value: Any, minimum: int, maximum: int) -> int:
    """``value`` as an int within [minimum, maximum] (2 or 2.0, not 2.5, True, NaN or inf).

    Raises:
        TuningError: naming ``name``.
    """
    number = finite_number(name, value)
    if number != int(number):
        raise TuningError('%s must be a whole number, got %s' % (name, brief(value)))
    if not minimum <= number <= maximum:
        raise TuningError('%s must be within [%d, %d], got %d' % (name, minimum, maximum, number))
    return int(number)


def check_names(changes: Mapping[str, Any], known: Collection[str]) -> None:
    """Raises TuningError when ``changes`` (a dict) names a setting not in ``known``."""
    unknown = sorted(str(name) for name in changes if name not in known)
    if unknown:
        raise TuningError('%s cannot be tuned (tunable: %s)' % (brief(unknown[0], 60), ', '.join(sorted(known))))
