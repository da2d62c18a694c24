"""The one reader of rosbags for the offline commands (``record`` from a bag of Holistic
messages, ``evaluate`` from a bag of images or Holistic messages).

rosbag imports rospy, so it stays here, among the commands, and out of the library.
"""

HOLISTIC_TYPE = 'sk_tracking/Holistic'
IMAGE_TYPES = ('sensor_msgs/Image', 'sensor_msgs/CompressedImage')


def choose_topic(path, topics, topic, kinds):
    """The (topic, type) to read from a bag's ``{topic: type}``.

    Args:
        path: the bag (for messages).
        topics: every topic of the bag -> its message type.
        topic: the topic asked for (either spelling: ``rosbag record`` keeps a relative
            topic as given, "H_Topic"), or None for the only topic of the first group of
            ``kinds`` that the bag has.
        kinds: groups of message types, in order of preference.

    Raises:
        CommandError: no such topic, or several where one is needed.
    """
    from sk_tracking.commands import CommandError
    wanted = [kind for group in kinds for kind in group]
    usable = {t: kind for t, kind in topics.items() if kind in wanted}
    what = ' or '.join(wanted)
    if topic is not None:
        same = [t for t in usable if t.lstrip('/') == topic.lstrip('/')]
        if len(same) != 1:
            raise CommandError('%s has no %s topic %s (it has: %s)'
                               % (path, what, topic, ', '.join(sorted(usable)) or 'none'))
        return same[0], usable[same[0]]
    for group in kinds:
        found = sorted(t for t, kind in usable.items() if kind in group)
        if len(found) == 1:
            return found[0], usable[found[0]]
        if len(found) > 1:
            raise CommandError('%s has several %s topics (%s): choose one with --topic'
                               % (path, ' or '.join(group), ', '.join(found)))
    raise CommandError('%s has no %s topic (it has: %s)' % (path, what, ', '.join(sorted(topics)) or 'nothing'))


def read_bag(path, topic=None, kinds=((HOLISTIC_TYPE,),)):
    """Yields (message type, t_s, msg) of one topic of a bag, in the bag's order; t_s is the
    header stamp (the bag's receive time when the stamp is zero).

    Args:
        path: the .bag file.
        topic: see :func:`choose_topic`.
        kinds: see :func:`choose_topic`.

    Raises:
        CommandError: when the bag cannot be read or has no such topic.
    """
    import rosbag
    from sk_tracking.commands import CommandError
    from sk_tracking.core import files
    try:
        bag = rosbag.Bag(files.open_regular(path))  # a FIFO or a device is refused by name, never read
    except OSError as exc:
        raise CommandError('%s: not a readable bag: %s' % (path, exc.strerror or exc)) from None
    except Exception as exc:  # rosbag raises ROSBagException, ValueError, OSError alike
        raise CommandError('%s: not a readable bag: %s' % (path, exc)) from None
    with bag:
        info = bag.get_type_and_topic_info().topics
        topic, kind = choose_topic(path, {t: i.msg_type for t, i in info.items()}, topic, kinds)
        for _, msg, t in bag.read_messages(topics=[topic]):
            stamp = msg.header.stamp
            yield kind, (stamp.to_sec() if not stamp.is_zero() else t.to_sec()), msg
