"""Replay in video time: ROS time follows the frames, and nothing runs ahead of them.

In video time the publisher processes every frame of a recorded source and publishes
``/clock`` from the frames' timestamps (as ``rosbag play --clock`` does); every node of
the launch runs with ``use_sim_time``. The outcome of a replay then cannot depend on how
fast the machine is, provided no node is still working on frame k when the clock moves
to frame k+1. The publisher therefore runs a lockstep per frame k, stamped t_k:

1. read frame k and publish ``/clock`` = t_k; the simulator steps its physics up to t_k
   with the command it holds (and stamps its odometry t_k);
2. run MediaPipe on frame k;
3. wait until every ``clock_sync_topics`` has published a message stamped >= t_k (the
   simulator has reached t_k; normally long before MediaPipe is done);
4. publish the landmarks stamped t_k;
5. wait until every ``sync_topics`` has published a message stamped >= t_k (robot
   control has acted on the gesture of frame k and published its command).

Only then is frame k+1 read. A topic that does not answer within ``sync_timeout_s``
(wall clock) is logged and no longer waited for, so a dead consumer stalls the replay
once, not at every frame (the replay is then no longer in lockstep with it).

This module holds the ROS-free parts: the parameters, the frame -> stamp mapping, the
per-topic acknowledgement tracker, and reading the stamp of any message that starts
with a std_msgs/Header from its serialized bytes (so a sync topic may be of any type).
"""

import collections
import math
import struct
import threading
import time
from typing import Any, Callable, Dict, Iterable, List, Optional, Set

from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.core.params import ParameterError

#: ROS time of a replay's first frame. Not 0: rospy treats time 0 as "no clock yet".
DEFAULT_CLOCK_START_S = 1.0
MAX_SYNC_TIMEOUT_S = 600.0
MAX_CLOCK_START_S = 1e9

VideoTimeConfig = collections.namedtuple('VideoTimeConfig', [
    'enabled', 'sync_topics', 'clock_sync_topics', 'sync_timeout_s', 'clock_start_s'])
VideoTimeConfig.__doc__ = """The publisher's video-time parameters (:data:`VIDEO_TIME_PARAMETERS`).

Attributes:
    enabled: ``video_time`` parameter: replay in video time (see the module docstring).
    sync_topics: topics waited on after the landmarks of a frame are published.
    clock_sync_topics: topics waited on after /clock moved, before the landmarks go out.
    sync_timeout_s: the longest wall-clock wait for one topic's acknowledgement.
    clock_start_s: ROS time of the first frame.
"""

#: The publisher's video-time parameters, a group of its declaration (sk_tracking.nodes).
VIDEO_TIME_PARAMETERS = Declaration('video time', [
    Parameter('video_time', 'flag', False,
              'replay a recorded source in video time: every frame, /clock from the frames, a lockstep per frame'),
    Parameter('sync_topics', 'topics', '',
              'video time: topics (any message with a Header) that acknowledge each frame\'s stamp before the '
              'next frame', optional=True),
    Parameter('clock_sync_topics', 'topics', '',
              'video time: topics that must reach each /clock before the frame\'s landmarks go out (odom)',
              optional=True),
    Parameter('sync_timeout_s', 'number', 10.0,
              'video time: the longest wall-clock wait for one topic\'s acknowledgement; then it is dropped',
              minimum=0.0, above=True, maximum=MAX_SYNC_TIMEOUT_S, unit='s'),
    Parameter('clock_start_s', 'number', DEFAULT_CLOCK_START_S,
              'video time: the ROS time of the first frame (a bag keeps its recorded times)',
              minimum=0.0, above=True, maximum=MAX_CLOCK_START_S, unit='s'),
])


def video_time_config(lookup: Callable[[str], Any]) -> VideoTimeConfig:
    """Reads the video-time parameters (:data:`VIDEO_TIME_PARAMETERS`).

    Args:
        lookup: callable name -> value or MISSING.

    Raises:
        ParameterError: naming the bad parameter (sync topics given without video_time,
            a timeout that is not a number in (0, 600] s, ...).
    """
    v = VIDEO_TIME_PARAMETERS.read(lookup)
    if (v.sync_topics or v.clock_sync_topics) and not v.video_time:
        raise ParameterError('parameters sync_topics/clock_sync_topics need video_time: true')
    return VideoTimeConfig(v.video_time, v.sync_topics, v.clock_sync_topics, v.sync_timeout_s, v.clock_start_s)


class VideoClock:
    """Maps frames to stamps: frame k of a source at ``fps`` is ``start_s + k / fps``.

    The frame index, not the source's own position, so that a looping source keeps
    counting forward (ROS time never jumps back).

    Args:
        fps: the source's frame rate, > 0.
        start_s: the stamp of frame 0.
    """

    def __init__(self, fps: float, start_s: float = DEFAULT_CLOCK_START_S) -> None:
        if not (isinstance(fps, (int, float)) and math.isfinite(fps) and fps > 0):
            raise ValueError('fps must be a positive number, got %r' % (fps,))
        self.fps = float(fps)
        self.start_s = float(start_s)

    def stamp_s(self, frame_index: int) -> float:
        """The ROS time (s) of frame ``frame_index``."""
        return self.start_s + frame_index / self.fps

    @property
    def period_s(self) -> float:
        return 1.0 / self.fps


_HEADER_STAMP = struct.Struct('<III')  # seq, stamp.secs, stamp.nsecs


def header_stamp_s(buffer: bytes) -> float:
    """The header stamp (s) of a serialized message whose first field is a std_msgs/Header.

    Gesture, Odometry, JointState, Image, std_msgs/Header itself and every *Stamped
    message start with one, so one subscriber (rospy.AnyMsg) can acknowledge any of them.

    Raises:
        ValueError: the buffer is shorter than a header.
    """
    if len(buffer) < _HEADER_STAMP.size:
        raise ValueError('message of %d bytes is too short for a std_msgs/Header' % len(buffer))
    _, secs, nsecs = _HEADER_STAMP.unpack_from(buffer, 0)
    return secs + nsecs * 1e-9


def starts_with_header(definition: str, msg_type: str = '') -> bool:
    """Whether a message starts with a std_msgs/Header (see :func:`header_stamp_s`): its
    type is std_msgs/Header, or its definition's first field is one.

    Args:
        definition: the ``message_definition`` of a connection header (gendeps' full text).
        msg_type: the message type (``std_msgs/Header``, ``nav_msgs/Odometry``).
    """
    if msg_type == 'std_msgs/Header':
        return True
    for line in definition.splitlines():
        line = line.split('#', 1)[0].strip()
        if line:
            return line.split()[0] in ('Header', 'std_msgs/Header')
    return False


class AckTracker:
    """The newest stamp each topic has acknowledged, and waiting for one to reach a time.

    Thread-safe: subscriber callbacks call :meth:`ack`, the publisher's loop :meth:`wait`.

    Args:
        topics: the topic names acknowledgements come from.
        clock: wall-clock seconds for the timeouts (monotonic).
    """

    #: Stamps are compared with this slack: a stamp goes through a float and back.
    TOLERANCE_S = 1e-6

    def __init__(self, topics: Iterable[str], clock: Callable[[], float] = time.monotonic) -> None:
        self.topics = tuple(topics)
        self._clock = clock
        self._cond = threading.Condition()
        self._latest: Dict[str, Optional[float]] = {t: None for t in self.topics}
        self.timeouts: collections.Counter = collections.Counter()
        #: Topics that timed out and are no longer waited for.
        self.dropped: Set[str] = set()

    def ack(self, topic: str, stamp_s: float) -> None:
        """Records that ``topic`` published a message stamped ``stamp_s``."""
        with self._cond:
            latest = self._latest.get(topic)
            if latest is None or stamp_s > latest:
                self._latest[topic] = stamp_s
            self._cond.notify_all()

    def latest(self, topic: str) -> Optional[float]:
        with self._cond:
            return self._latest.get(topic)

    def lagging(self, stamp_s: float) -> List[str]:
        """The topics whose newest acknowledgement is older than ``stamp_s``."""
        with self._cond:
            return self._lagging_locked(stamp_s)

    def _lagging_locked(self, stamp_s: float) -> List[str]:
        return [t for t, s in self._latest.items()
                if t not in self.dropped and (s is None or s < stamp_s - self.TOLERANCE_S)]

    def drop(self, topics: Iterable[str]) -> None:
        """Stops waiting for ``topics``."""
        with self._cond:
            self.dropped.update(topics)

    def wait(self, stamp_s: float, timeout_s: float, should_stop: Callable[[], bool] = lambda: False,
             drop_on_timeout: bool = True) -> List[str]:
        """Blocks until every topic acknowledged ``stamp_s``, ``timeout_s`` passed, or should_stop().

        Args:
            drop_on_timeout: when the timeout runs out, stop waiting for the topics
                that had not answered (see :meth:`drop`).

        Returns:
            The topics that had not acknowledged when it returned ([] when all did);
            each of them is counted in ``timeouts`` when the timeout ran out.
        """
        deadline = self._clock() + timeout_s
        with self._cond:
            while True:
                lagging = self._lagging_locked(stamp_s)
                if not lagging or should_stop():
                    return lagging
                left = deadline - self._clock()
                if left <= 0:
                    self.timeouts.update(lagging)
                    if drop_on_timeout:
                        self.dropped.update(lagging)
                    return lagging
                self._cond.wait(min(left, 0.1))


class RecordingAck:
    """What a bag recorder inside the lockstep acknowledges (scripts/bag_recorder.py in video time).

    The recorder acknowledges time t once every recorded topic has had a message stamped
    >= t written to the bag. So a publisher that lists the recorder's acknowledgement among
    its ``sync_topics`` starts frame 0 only after the recorder is connected to every
    recorded topic and has written the start-up probes, and goes on to frame k+1 only
    after frame k is in the bag: the bag holds the whole run by construction, however late
    the recorder connected and however busy the machine is.

    A topic whose messages carry no std_msgs/Header (no stamp to compare) is recorded but
    left out of the rule once :meth:`unstamped` says so. Not thread-safe: the recorder calls
    it under the lock it writes the bag with.

    Args:
        topics: the recorded topics (resolved names).
    """

    def __init__(self, topics: Iterable[str]):
        self._latest: Dict[str, Optional[float]] = {t: None for t in topics}
        self.acknowledged_s: Optional[float] = None

    def unstamped(self, topic: str) -> None:
        """Leaves ``topic`` out of the rule: its messages have no header stamp."""
        self._latest.pop(topic, None)

    def recorded(self, topic: str, stamp_s: float) -> Optional[float]:
        """Notes that a message of ``topic`` stamped ``stamp_s`` (s) is in the bag.

        Returns:
            The new acknowledged time (s) when it moved forward, else None.
        """
        if topic not in self._latest:
            return None
        latest = self._latest[topic]
        if latest is None or stamp_s > latest:
            self._latest[topic] = stamp_s
        stamps = [s for s in self._latest.values() if s is not None]
        if not stamps or len(stamps) < len(self._latest):
            return None  # a topic has not reached the bag yet (not connected)
        reached = min(stamps)
        if self.acknowledged_s is not None and reached <= self.acknowledged_s:
            return None
        self.acknowledged_s = reached
        return reached
