"""The publisher's ``bag:FILE[:TOPIC]`` source: a recorded run played back exactly.

A bag's image topic (sensor_msgs/Image or CompressedImage) is played as frames for
MediaPipe (:class:`BagImageSource`); a bag's ``H_Topic`` (sk_tracking/Holistic) is
played as the recorded landmark messages themselves (:class:`BagHolisticSource`), which
the publisher sends on again without running MediaPipe (:class:`HolisticRepublisher`).
TOPIC may be left out when the bag holds exactly one image or Holistic topic.

Each frame keeps the ROS time it was recorded at (its header stamp; the bag's receive
time when the stamp is zero): ``recorded_clock`` is True, so in video time the replay's
/clock and stamps are the recorded run's, frame for frame, and the chain downstream
drives the same path. Messages that are not later than the one before (a video-time
run's repeated start-up probes) are left out. In wall-clock time the bag plays at its
recorded pace (``realtime``) or as fast as asked.

The bag is read through sk_tracking.data.bags (the one rosbag reader): a file that
is missing or not a bag is a SourceError (exit 1); a missing, ambiguous or wrong-typed
topic a BagTopicError (a ConfigurationError: exit 2, naming ``source``). A recorded
message that cannot be used (an image that does not decode, a malformed Holistic) is
logged throttled and dropped.
"""

import os
import statistics
import time

import rospy

from sk_tracking.core.names import frame_id_problem
from sk_tracking.data.bags import HOLISTIC_TYPE, IMAGE_TYPES, BagError, bag_topics, choose_topic, open_bag
from sk_tracking.msg import Holistic
from sk_tracking.perception.image_messages import ImageConversionError, image_from_message
from sk_tracking.perception.layout import LayoutError
from sk_tracking.perception.sources import Frame, FrameSource, Pacer, SourceError, crop, crop_region
from sk_tracking.perception.video_time import header_stamp_s
from sk_tracking.ros.convert import HolisticReader

BAG_PREFIX = 'bag:'
#: Seconds between two warnings about dropped recorded messages.
WARN_PERIOD_S = 5.0
#: A bag's frame rate when its stamps do not tell one (a single message).
DEFAULT_FPS = 30.0


def split_bag_spec(rest):
    """(file, topic or None) of the value after ``bag:`` (FILE or FILE:TOPIC).

    An existing file wins: ``a:b.bag`` is the file when it exists.
    """
    path = os.path.expanduser(rest)
    if os.path.exists(path) or ':' not in rest:
        return path, None
    path, topic = rest.rsplit(':', 1)
    return os.path.expanduser(path.strip()), topic.strip() or None


def open_bag_source(rest, options):
    """The opener of ``bag:`` (see sk_tracking.ros.source_openers): an image or a Holistic bag source.

    Raises:
        SourceError: the bag does not open (the data layer's BagError, raised on as the
            source protocol's error); BagTopicError: no usable topic, or several.
    """
    path, topic = split_bag_spec(rest)
    try:
        with open_bag(path) as bag:
            topic, kind = choose_topic('parameter source: bag %s' % path, bag_topics(bag), topic,
                                       ((HOLISTIC_TYPE,) + IMAGE_TYPES,), 'give one as bag:FILE:TOPIC')
        cls = BagHolisticSource if kind == HOLISTIC_TYPE else BagImageSource
        return cls(path, topic, realtime=options.realtime, loop=options.loop, roi=options.roi)
    except BagError as exc:
        raise SourceError(str(exc)) from None


class BagSource(FrameSource):
    """What both bag sources share: the topic's stamps read at opening, pacing, looping.

    Args:
        path: the .bag file. topic: its topic (as the bag spells it).
        realtime: pace frames at their recorded times (wall clock).
        loop: start again at the end; ROS time goes on (each pass is shifted by the
            recording's length and one period), never back.
        roi: optional (x, y, w, h) crop (images only).

    Attributes:
        first_stamp_s: the recorded time of the first frame played.
        start_s: the time of the replay's start-up probes, before the first frame: one
            period before it, or a recorded run's own probe time (:class:`BagHolisticSource`).
        end_s: the time of the replay's closing "nobody", after the last frame: one period
            after it, or a recorded run's own (:class:`BagHolisticSource`).
        n_frames: frames one pass plays (messages later than the one before).
        skipped: messages left out at opening (not later than the one before).
    """

    recorded_clock = True

    def __init__(self, path, topic, realtime=False, loop=False, roi=None):
        super().__init__(roi)
        self.path, self.topic = path, topic
        self.description = 'bag %s topic %s' % (path, topic)
        self.live = bool(realtime)
        self.loop = bool(loop)
        self._bag = open_bag(path)
        try:
            self._keep, stamps = self._scan()
        except BagError:
            self._bag.close()
            raise
        if not stamps:
            self._bag.close()
            raise SourceError('%s holds no message' % self.description)
        self.n_frames = len(stamps)
        self.skipped = sum(1 for keep in self._keep if not keep)
        self.first_stamp_s = stamps[0]
        periods = [b - a for a, b in zip(stamps, stamps[1:])]
        self.fps = 1.0 / statistics.median(periods) if periods else DEFAULT_FPS
        self.start_s = self.first_stamp_s - 1.0 / self.fps
        self.end_s = stamps[-1] + 1.0 / self.fps
        self._span_s = stamps[-1] - stamps[0] + 1.0 / self.fps
        self._stamps = stamps
        #: The numbers of the messages that stand for the start-up probes (not played in the
        #: first pass) and for the closing "nobody" (not played when not looping).
        self._leading = self._trailing = None
        self._pacer = Pacer(self.live)
        self._passes = 0
        self._messages = None
        self._dropped_logged = 0
        self.dropped_messages = 0

    def _scan(self):
        """Which messages are played (later than the one kept before) and their stamps, from raw bytes."""
        keep, stamps = [], []
        for _, raw, t in self._bag.read_messages(topics=[self.topic], raw=True):
            try:
                stamp_s = header_stamp_s(raw[1]) or t.to_sec()
            except ValueError:
                stamp_s = None  # too short for a header: dropped when read
            ok = stamp_s is not None and (not stamps or stamp_s > stamps[-1])
            keep.append(ok)
            if ok:
                stamps.append(stamp_s)
        return keep, stamps

    def _next_message(self):
        """(recorded stamp s, msg) of the next message to play, or None at the end."""
        while True:
            if self._messages is None:
                self._messages = enumerate(self._bag.read_messages(topics=[self.topic]))
            item = next(self._messages, None)
            if item is None:
                if not self.loop:
                    return None
                self._messages = None
                self._passes += 1
                continue
            number, (_, msg, t) = item
            if (number == self._leading and self._passes == 0) or number == self._trailing:
                continue
            if number < len(self._keep) and self._keep[number]:
                stamp = msg.header.stamp
                return (stamp.to_sec() if not stamp.is_zero() else t.to_sec()) + self._passes * self._span_s, msg

    def _drop(self, why):
        self.dropped_messages += 1
        rospy.logwarn_throttle(WARN_PERIOD_S, 'dropping a recorded message of %s: %s (%d dropped so far)'
                               % (self.description, why, self.dropped_messages))

    def _frame_id(self, msg):
        frame_id = msg.header.frame_id or None
        if frame_id is not None and frame_id_problem(frame_id):
            return None  # TF refuses it: the node's frame_id parameter instead
        return frame_id

    def read(self):
        while True:
            item = self._next_message()
            if item is None:
                return None
            stamp_s, msg = item
            frame = self._to_frame(stamp_s, msg)
            if frame is not None:
                self._pacer.wait(stamp_s - self.first_stamp_s)
                self.frames_read += 1
                return frame

    def _to_frame(self, stamp_s, msg):
        raise NotImplementedError

    def close(self):
        if self._bag is not None:
            self._bag.close()
            self._bag = None


class BagImageSource(BagSource):
    """A bag's sensor_msgs/Image or CompressedImage topic as frames (see :class:`BagSource`)."""

    def __init__(self, path, topic, realtime=False, loop=False, roi=None):
        super().__init__(path, topic, realtime, loop, roi)
        self._first_size = self._first_usable()
        if self._first_size is None:
            self.close()
            raise SourceError('%s holds no usable message' % self.description)

    def _first_usable(self):
        """(width, height) of the first image that decodes, after the crop, or None."""
        for _, msg, _ in self._bag.read_messages(topics=[self.topic]):
            try:
                image = crop(image_from_message(msg), self.roi)
            except (ImageConversionError, SourceError):
                continue
            return image.shape[1], image.shape[0]
        return None

    @property
    def frame_size(self):
        """(width, height) of the frames, after the crop."""
        return self._first_size

    def _to_frame(self, stamp_s, msg):
        try:
            full = image_from_message(msg)
            image = crop(full, self.roi)
        except (ImageConversionError, SourceError) as exc:
            self._drop(str(exc))
            return None
        return self._make(image, stamp_s, self._frame_id(msg), crop_region(full.shape, self.roi))

    def _make(self, image, stamp_s, frame_id, region=None, message=None):
        return Frame(image, self.frames_read, time.time(), stamp_s, frame_id, region, message)


class BagHolisticSource(BagImageSource):
    """A bag's Holistic topic: each frame's ``message`` is the recorded message, ``image`` None.

    A first message with nobody in it stands for a video-time run's start-up probes: the
    replay's probes go out at its time (so /clock starts where the recorded run's did,
    and the simulator steps the same physics) and it is not played as a frame; so does a
    last one for the run's closing "nobody" (when not looping): the replay's own goes out
    at its time. Their content is what a probe and the closing message carry, nobody, so
    nothing is lost, and the replay sends the recorded run's messages, one for one.

    Attributes:
        layout: the Layout of the first well-formed message (the parts the replay's
            "nobody" messages carry).
    """

    landmark_messages = True
    layout = None

    def __init__(self, path, topic, realtime=False, loop=False, roi=None):
        super().__init__(path, topic, realtime, loop, roi)
        kept = [number for number, keep in enumerate(self._keep) if keep]
        nobody = {}
        for number, (_, msg, _) in enumerate(self._bag.read_messages(topics=[self.topic])):
            if number in (kept[0], kept[-1]):
                nobody[number] = not any(msg.present)
        if nobody[kept[0]] and len(kept) > 1:
            self._leading = kept[0]
            self.start_s, self.first_stamp_s = self._stamps[0], self._stamps[1]
            self.n_frames -= 1
        if nobody[kept[-1]] and not self.loop and self.n_frames > 1:
            self._trailing = kept[-1]
            self.end_s = self._stamps[-1]
            self.n_frames -= 1

    def _first_usable(self):
        """(width, height) of the first well-formed message (its layout kept), or None."""
        self._reader = HolisticReader()
        for _, msg, _ in self._bag.read_messages(topics=[self.topic]):
            try:
                self.layout = self._reader.read(msg)[0]
            except LayoutError:
                continue
            return msg.width, msg.height
        return None

    def _to_frame(self, stamp_s, msg):
        try:
            self._reader.read(msg)
        except LayoutError as exc:
            self._drop('malformed Holistic message: %s' % exc)
            return None
        # Our own message class (a bag of an older definition gives rosbag's own class).
        out = Holistic(header=msg.header, H_Key=list(msg.H_Key), Name=msg.Name, parts=list(msg.parts),
                       present=list(msg.present), width=msg.width, height=msg.height,
                       operator_id=getattr(msg, 'operator_id', ''))
        return self._make(None, stamp_s, self._frame_id(msg), message=out)
