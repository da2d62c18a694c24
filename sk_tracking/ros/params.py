"""Parameter lookup for nodes: private ``~name`` first, then the global ``/name``."""

import sys

import rospy

from sk_tracking.core.params import MISSING, ParameterError


def lookup(name):
    """The value of ``~name``, else of the original project's global ``/name``, else MISSING."""
    for key in ('~' + name, '/' + name):
        if rospy.has_param(key):
            return rospy.get_param(key)
    return MISSING


def private_lookup(name):
    """The value of ``~name`` or MISSING (for parameters the original project never had)."""
    key = '~' + name
    return rospy.get_param(key) if rospy.has_param(key) else MISSING


def build_or_exit(build, errors=(ParameterError,)):
    """Calls ``build()`` (a node's configuration, or the node); on one of ``errors`` logs it
    as fatal, naming the node, and exits with status 2.

    Library constructors raise their own ValueError subclasses whose messages use the
    parameter names, so nodes list those in ``errors``.
    """
    try:
        return build()
    except errors as exc:
        rospy.logfatal('%s: bad parameter: %s', rospy.get_name(), exc)
        sys.exit(2)
