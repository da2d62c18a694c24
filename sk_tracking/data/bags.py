"""The one reader of rosbags: the offline commands (``record``, ``evaluate``) and the
publisher's ``bag:`` source (sk_tracking.ros.bag_source) all read bags through it; and
the video-time recorder's writer (:class:`BagWriter`, scripts/bag_recorder.py).

It uses rosbag as a file reader only (no master, no node); every other module of the
library stays free of ROS (test_layering checks that this is rosbag's only importer).
Errors are :class:`BagError` (a DataError: the file is not a bag that can be read; the
``bag:`` source raises it on as a SourceError); a topic the bag does not have, or several
where one is needed, is a ConfigurationError (:class:`BagTopicError`): the user fixes it
in the parameter or option that names the topic.
"""

import os
import time
from typing import Mapping, Optional

from sk_tracking.core.errors import ConfigurationError, DataError

HOLISTIC_TYPE = 'sk_tracking/Holistic'
IMAGE_TYPES = ('sensor_msgs/Image', 'sensor_msgs/CompressedImage')


class BagError(DataError):
    """A bag that cannot be read (missing, not a regular file, not a bag) or written; the message names it."""


class BagTopicError(ConfigurationError):
    """The bag has no such topic, or several where one is needed; the message lists its topics."""


def choose_topic(path, topics, topic, kinds, choose_hint='choose one with --topic'):
    """The (topic, type) to read from a bag's ``{topic: type}``.

    Args:
        path: the bag (for messages).
        topics: every topic of the bag -> its message type.
        topic: the topic asked for (either spelling: ``rosbag record`` keeps a relative
            topic as given, "H_Topic"), or None for the only topic of the first group of
            ``kinds`` that the bag has.
        kinds: groups of message types, in order of preference.
        choose_hint: how the user names a topic, for the "several topics" message.

    Raises:
        BagTopicError: no such topic, a topic of another type, or several where one is needed.
    """
    wanted = [kind for group in kinds for kind in group]
    usable = {t: kind for t, kind in topics.items() if kind in wanted}
    what = ' or '.join(wanted)
    if topic is not None:
        same = [t for t in usable if t.lstrip('/') == topic.lstrip('/')]
        if len(same) == 1:
            return same[0], usable[same[0]]
        other = [t for t in topics if t.lstrip('/') == topic.lstrip('/')]
        if other:
            raise BagTopicError('%s: topic %s holds %s, not %s' % (path, other[0], topics[other[0]], what))
        raise BagTopicError('%s has no %s topic %s (it has: %s)'
                            % (path, what, topic, ', '.join(sorted(usable)) or 'none'))
    for group in kinds:
        found = sorted(t for t, kind in usable.items() if kind in group)
        if len(found) == 1:
            return found[0], usable[found[0]]
        if len(found) > 1:
            raise BagTopicError('%s has several %s topics (%s): %s'
                                % (path, ' or '.join(group), ', '.join(found), choose_hint))
    raise BagTopicError('%s has no %s topic (it has: %s)' % (path, what, ', '.join(sorted(topics)) or 'nothing'))


def open_bag(path):
    """An open rosbag.Bag of a regular file (a FIFO or a device is refused by name, never read).

    Raises:
        BagError: naming the file when it is missing or not a readable bag.
    """
    import rosbag
    from sk_tracking.core import files
    try:
        return rosbag.Bag(files.open_regular(path))
    except FileNotFoundError:
        raise BagError('%s: no such bag' % path) from None
    except OSError as exc:
        raise BagError('%s: not a readable bag: %s' % (path, exc.strerror or exc)) from None
    except Exception as exc:  # rosbag raises ROSBagException, ValueError, OSError alike
        raise BagError('%s: not a readable bag: %s' % (path, exc)) from None


def bag_topics(bag):
    """{topic: message type} of an open bag."""
    return {t: i.msg_type for t, i in bag.get_type_and_topic_info().topics.items()}


def message_time_s(msg, received):
    """A message's header stamp (s), or the bag's receive time when the stamp is zero."""
    stamp = msg.header.stamp
    return stamp.to_sec() if not stamp.is_zero() else received.to_sec()


def read_bag(path, topic=None, kinds=((HOLISTIC_TYPE,),), choose_hint='choose one with --topic'):
    """Yields (message type, t_s, msg) of one topic of a bag, in the bag's order; t_s is the
    header stamp (the bag's receive time when the stamp is zero).

    Args:
        path: the .bag file.
        topic, kinds, choose_hint: see :func:`choose_topic`.

    Raises:
        BagError: when the bag cannot be read; BagTopicError: it has no such topic.
    """
    with open_bag(path) as bag:
        topic, kind = choose_topic(path, bag_topics(bag), topic, kinds, choose_hint)
        for _, msg, t in bag.read_messages(topics=[topic]):
            yield kind, message_time_s(msg, t), msg


class BagWriter:
    """Writes serialized messages of any type into ``PREFIX_<date>.bag``, as ``rosbag record -o``
    names it: ``.bag.active`` while open, renamed to ``.bag`` by :meth:`close`.

    Messages are written as received (serialized bytes and their connection header), so
    no message class is needed, as with ``rosbag record``.

    Args:
        prefix: the checked prefix (sk_tracking.data.project.bag_prefix), its folder made.
        now: wall-clock seconds, for the date in the name.

    Raises:
        BagError: the bag cannot be created (a file of that name exists, no permission).
    """

    def __init__(self, prefix: str, now: Optional[float] = None):
        import rosbag
        stamp = time.strftime('_%Y-%m-%d-%H-%M-%S', time.localtime(time.time() if now is None else now))
        self.path = prefix + stamp + '.bag'
        self.active_path = self.path + '.active'
        for path in (self.path, self.active_path):
            if os.path.lexists(path):
                raise BagError('%s exists already: not overwritten' % path)
        try:
            self._bag = rosbag.Bag(self.active_path, 'w')
        except Exception as exc:  # rosbag raises OSError, ROSBagException, ValueError alike
            raise BagError('%s: cannot create the bag: %s' % (self.active_path, exc)) from None
        self.messages = 0

    def write(self, topic: str, data: bytes, stamp_s: float, connection: Mapping[str, str]) -> None:
        """Appends one serialized message.

        Args:
            topic: the topic (resolved name).
            data: the serialized message.
            stamp_s: its time in the bag (s, > 0).
            connection: its connection header (``type``, ``md5sum``, ``message_definition``, ...).
        """
        import genpy
        msg_type, md5sum = connection['type'], connection['md5sum']
        # The class rosbag would otherwise import: only its checksum and definition are used.
        pytype = type('RecordedType', (), {'_md5sum': md5sum, '_full_text': connection.get('message_definition', ''),
                                           '_type': msg_type})
        header = dict(connection, topic=topic)
        self._bag.write(topic, (msg_type, data, md5sum, pytype), genpy.Time.from_sec(stamp_s), raw=True,
                        connection_header=header)
        self.messages += 1

    def close(self) -> str:
        """Closes the bag and renames it to its final name (returned); a second call does nothing."""
        if self._bag is not None:
            self._bag.close()
            self._bag = None
            os.rename(self.active_path, self.path)
        return self.path
