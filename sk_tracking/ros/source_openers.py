"""The sources that need ROS, registered in the library's source registry at import:

- ``topic:NAME``: an image topic (sk_tracking.ros.image_source: sensor_msgs/Image, or
  CompressedImage when the master lists it so), wall-clock time only;
- ``compressed:NAME``: a sensor_msgs/CompressedImage topic, whatever the master lists;
- ``bag:FILE[:TOPIC]``: a recorded image or Holistic topic (sk_tracking.ros.bag_source).

:func:`open_configured_source` opens the ``source`` parameter of a perception node with
every opener registered.
"""

from typing import Any

from sk_tracking.core.params import ParameterError
from sk_tracking.perception.publisher_config import COMPRESSED_PREFIX, TOPIC_PREFIX  # declared beside their check
from sk_tracking.perception.source_registry import SourceOptions, open_source, refuse_in_video_time, register_source
from sk_tracking.perception.sources import FrameSource
from sk_tracking.ros.bag_source import BAG_PREFIX, open_bag_source
from sk_tracking.ros.image_source import ImageTopicSource


def open_topic_source(rest: str, options: SourceOptions, compressed: bool = False) -> FrameSource:
    """The opener of ``topic:``: an image topic (refused in video time: it runs on its own clock)."""
    refuse_in_video_time(options, 'image topic %s' % rest)
    return ImageTopicSource(rest, roi=options.roi, compressed=compressed)


def open_compressed_source(rest: str, options: SourceOptions) -> FrameSource:
    """The opener of ``compressed:``: a CompressedImage topic (refused in video time)."""
    return open_topic_source(rest, options, compressed=True)


register_source(TOPIC_PREFIX, open_topic_source, 'an image topic')
register_source(COMPRESSED_PREFIX, open_compressed_source, 'a CompressedImage topic')
register_source(BAG_PREFIX, open_bag_source, 'a bag FILE or FILE:TOPIC')


def open_configured_source(config: Any, video_time: bool = False, images_only: bool = False) -> FrameSource:
    """The frame source the perception node's configuration names.

    In video time a recorded source is read as fast as the lockstep asks (never paced);
    a camera or an image topic runs on its own clock and is refused. ``images_only``: a
    source of recorded landmark messages (a bag's Holistic topic) is refused (the
    operator publisher needs pixels).

    Raises:
        SourceError: the source does not open.
        ConfigurationError: the value or the mode cannot work (an unknown prefix, video
            time on a camera, a bag's topic that is missing or ambiguous).
    """
    source = open_source(config.source, realtime=config.realtime, loop=config.loop, roi=config.roi,
                         rate_hz=config.rate_hz, video_time=video_time)
    if images_only and source.landmark_messages:
        source.close()
        raise ParameterError('parameter source: %s holds landmark messages, not images; this node needs an '
                             'image topic (bag:FILE:TOPIC)' % source.description)
    return source
