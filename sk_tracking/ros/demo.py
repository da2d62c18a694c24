"""Start-up helpers shared by the hand-demo nodes: typed parameters, fatal exit on bad ones."""

import sys

import rospy

from sk_tracking.params import MISSING, ParameterError, parse_enable, parse_float
from sk_tracking.ros.params import lookup


class NodeParams:
    """Typed reads of the node's parameters (``~name``, then ``/name``), validated at once.

    Every method raises :class:`ParameterError` naming the parameter.
    """

    def __init__(self, lookup_fn=lookup):
        self._lookup = lookup_fn

    def raw(self, name, default):
        value = self._lookup(name)
        return default if value is MISSING else value

    def number(self, name, default, minimum=None, maximum=None):
        return parse_float(self.raw(name, default), name, minimum, maximum)

    def integer(self, name, default, minimum=None):
        value = self.number(name, default, minimum)
        if value != int(value):
            raise ParameterError('parameter %s must be an integer, got %r' % (name, value))
        return int(value)

    def flag(self, name, default):
        return parse_enable(self.raw(name, default), name)

    def text(self, name, default, choices=None):
        value = self.raw(name, default)
        if not isinstance(value, str) or (choices is not None and value not in choices):
            allowed = ' (one of %s)' % ', '.join(choices) if choices is not None else ''
            raise ParameterError('parameter %s must be a string%s, got %r' % (name, allowed, value))
        return value


def build_or_exit(build, errors=(ParameterError,)):
    """Calls ``build()``; on one of ``errors`` logs it as fatal and exits with status 2.

    Library constructors raise their own ValueError subclasses whose messages use the
    parameter names, so nodes list those here.
    """
    try:
        return build()
    except errors as exc:
        rospy.logfatal('bad parameter: %s', exc)
        sys.exit(2)
