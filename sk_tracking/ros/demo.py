"""Start-up helpers shared by the hand-demo nodes: typed parameters, fatal exit on bad ones."""

import sys

import rospy

from sk_tracking.params import ParameterError, Params
from sk_tracking.ros.params import lookup


class NodeParams(Params):
    """:class:`sk_tracking.params.Params` over the node's own parameters (``~name``, then ``/name``)."""

    def __init__(self, lookup_fn=lookup):
        super().__init__(lookup_fn)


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
