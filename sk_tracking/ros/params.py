"""Parameter lookup for nodes: private ``~name`` first, then the global ``/name``."""

import rospy

from sk_tracking.params import MISSING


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
