"""The offline commands' view of sk_tracking.data.bags (the one rosbag reader): its errors
as CommandError (exit 2), so ``record`` and ``evaluate`` print one line."""

from sk_tracking.data.bags import HOLISTIC_TYPE, IMAGE_TYPES, BagError, BagTopicError
from sk_tracking.data import bags

__all__ = ['HOLISTIC_TYPE', 'IMAGE_TYPES', 'read_bag']


def read_bag(path, topic=None, kinds=((HOLISTIC_TYPE,),)):
    """:func:`sk_tracking.data.bags.read_bag`, raising CommandError instead of BagError or BagTopicError."""
    from sk_tracking.commands import CommandError
    try:
        yield from bags.read_bag(path, topic, kinds)
    except (BagError, BagTopicError) as exc:
        raise CommandError(str(exc)) from None
