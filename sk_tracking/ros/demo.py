"""Start-up helpers shared by the hand-demo nodes: typed parameters, fatal exit on bad ones."""

from sk_tracking.core.params import Params
from sk_tracking.ros.params import build_or_exit, lookup

__all__ = ['NodeParams', 'build_or_exit']


class NodeParams(Params):
    """:class:`sk_tracking.core.params.Params` over the node's own parameters (``~name``, then ``/name``)."""

    def __init__(self, lookup_fn=lookup):
        super().__init__(lookup_fn)
