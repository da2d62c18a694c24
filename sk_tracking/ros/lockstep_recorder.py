"""A bag recorder inside the video-time lockstep (``bag_recorder.py --video-time``).

``rosbag record`` connects to the publishers of its topics on its own time: it can miss
a video-time run's first frames (the replay of its bag then starts a frame late). This
recorder subscribes to the same topics, writes every message as received into a bag
(sk_tracking.data.bags.BagWriter), and acknowledges on ``~recorded`` (std_msgs/Header) the
newest time every recorded topic has reached in the bag
(sk_tracking.perception.video_time.RecordingAck). Listed in the video-time publisher's
``sync_topics``, it holds frame 0 until it is connected and each next frame until the
last one is written: the bag holds the whole run, whatever the machine's load.
"""

import threading
import time
from typing import Dict, Iterable, Optional

import rospy
from std_msgs.msg import Header

from sk_tracking.data.bags import BagWriter
from sk_tracking.perception.video_time import RecordingAck, header_stamp_s, starts_with_header

#: Messages a topic may have waiting; the lockstep keeps about one frame in flight.
QUEUE_SIZE = 1000
ACK_TOPIC = '~recorded'


class LockstepRecorder:
    """Writes ``topics`` into ``writer`` and acknowledges what is written on ``~recorded``.

    A message's time in the bag is its header stamp (the frame's time in video time), or
    the ROS time it arrived at when it has no stamp.

    Args:
        writer: a sk_tracking.data.bags.BagWriter.
        topics: the topics to record (relative names resolve in the node's namespace).
    """

    def __init__(self, writer: BagWriter, topics: Iterable[str]):
        self.writer = writer
        self.topics = [rospy.resolve_name(t) for t in topics]
        self.ack = RecordingAck(self.topics)
        self._lock = threading.Lock()
        self._stamped: Dict[str, bool] = {}  # topic -> whether its messages start with a Header
        self._closed = False
        self.ack_pub = rospy.Publisher(ACK_TOPIC, Header, queue_size=100, latch=True)
        self._subs = [rospy.Subscriber(t, rospy.AnyMsg, self._on_message, callback_args=t, queue_size=QUEUE_SIZE)
                      for t in self.topics]
        rospy.loginfo('bag_recorder: recording %s into %s in the video-time lockstep: acknowledging on %s '
                      '(list it in the publisher\'s sync_topics)', ', '.join(self.topics), writer.active_path,
                      rospy.resolve_name(ACK_TOPIC))

    def _stamp_s(self, topic: str, msg: rospy.AnyMsg) -> Optional[float]:
        """The message's header stamp (s), or None when its type has none."""
        stamped = self._stamped.get(topic)
        if stamped is None:
            connection = msg._connection_header
            stamped = self._stamped[topic] = starts_with_header(connection.get('message_definition', ''),
                                                                connection.get('type', ''))
            if not stamped:
                self.ack.unstamped(topic)
                rospy.logwarn('bag_recorder: %s (%s) has no header stamp: recorded, but not waited for',
                              topic, msg._connection_header.get('type'))
        if not stamped:
            return None
        try:
            return header_stamp_s(msg._buff)
        except ValueError:
            return None

    def _on_message(self, msg: rospy.AnyMsg, topic: str) -> None:
        with self._lock:
            if self._closed:
                return
            stamp_s = self._stamp_s(topic, msg)
            bag_s = stamp_s or rospy.get_time() or time.time()
            self.writer.write(topic, msg._buff, bag_s, msg._connection_header)
            reached_s = self.ack.recorded(topic, stamp_s) if stamp_s is not None else None
            if reached_s is not None:
                self.ack_pub.publish(Header(stamp=rospy.Time.from_sec(reached_s)))

    def close(self) -> str:
        """Stops recording and closes the bag (renamed from .bag.active to .bag); returns its path."""
        with self._lock:
            if self._closed:
                return self.writer.path
            self._closed = True
            path = self.writer.close()
        for sub in self._subs:
            sub.unregister()
        rospy.loginfo('bag_recorder: %d messages in %s', self.writer.messages, path)
        return path
