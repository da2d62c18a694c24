"""The video-time publisher's ROS side: /clock out, acknowledgements in (see sk_tracking.perception.video_time)."""

import time

import rospy
from rosgraph_msgs.msg import Clock

from sk_tracking.perception.video_time import AckTracker, header_stamp_s

PRIME_RESEND_S = 0.5  # wall seconds between "nobody" probes while the chain connects


class Lockstep:
    """Publishes /clock and waits for the downstream nodes to acknowledge each stamp.

    Args:
        config: a video_time.VideoTimeConfig.
        should_stop: polled while waiting (rospy.is_shutdown and the like).
    """

    def __init__(self, config, should_stop):
        self.config = config
        self.should_stop = should_stop
        # Latched: a node that connects late still learns the current time at once.
        self.clock_pub = rospy.Publisher('/clock', Clock, queue_size=10, latch=True)
        self.sync = AckTracker(config.sync_topics)
        self.clock_sync = AckTracker(config.clock_sync_topics)
        self._subscribers = []
        for tracker in (self.sync, self.clock_sync):
            for topic in tracker.topics:
                self._subscribers.append(rospy.Subscriber(
                    topic, rospy.AnyMsg, self._on_ack, callback_args=(tracker, topic), queue_size=100))
        self.waits = 0
        self.now_s = None

    def _on_ack(self, msg, args):
        tracker, topic = args
        try:
            stamp_s = header_stamp_s(msg._buff)
        except ValueError as exc:
            rospy.logwarn_throttle(5.0, 'video time: %s: dropping acknowledgement: %s' % (topic, exc))
            return
        tracker.ack(topic, stamp_s)

    def advance(self, stamp_s):
        """Moves ROS time to ``stamp_s``."""
        self.now_s = stamp_s
        self.clock_pub.publish(Clock(clock=rospy.Time.from_sec(stamp_s)))

    def _wait(self, tracker, stamp_s, what):
        lagging = tracker.wait(stamp_s, self.config.sync_timeout_s, self.should_stop)
        if lagging and not self.should_stop():
            rospy.logerr('video time: no acknowledgement of t=%.3f s on %s within %.1f s (%s); going on '
                         'without waiting for it: the replay is no longer in lockstep with that node'
                         % (stamp_s, ', '.join(lagging), self.config.sync_timeout_s, what))
        return lagging

    def wait_clock_sync(self, stamp_s):
        """Waits until the clock_sync topics reached ``stamp_s`` (the simulator stepped to it)."""
        return self._wait(self.clock_sync, stamp_s, 'clock_sync_topics')

    def wait_sync(self, stamp_s):
        """Waits until the sync topics acknowledged ``stamp_s`` (robot control acted on the frame)."""
        return self._wait(self.sync, stamp_s, 'sync_topics')

    def prime(self, stamp_s, publish_nobody, timeout_s):
        """Before the first frame: waits until the whole chain answers at ``stamp_s``.

        Publishes /clock and a "nobody" message stamped ``stamp_s`` every PRIME_RESEND_S
        until every sync and clock-sync topic acknowledged it, so no node misses frame 0
        because its connections were still being made. "Nobody" leaves no state behind
        (the detector resets its smoothing, robot control stays stopped), so the number
        of probes does not change the replay.

        Returns:
            The topics that never answered within ``timeout_s`` wall seconds ([] when all did).
        """
        end = time.monotonic() + timeout_s
        lagging = []
        while not self.should_stop():
            self.advance(stamp_s)
            publish_nobody(stamp_s)
            self.waits += 1
            left = end - time.monotonic()
            wait_s = max(0.0, min(PRIME_RESEND_S, left))
            lagging = (self.clock_sync.wait(stamp_s, wait_s, self.should_stop, drop_on_timeout=False)
                       + self.sync.wait(stamp_s, wait_s, self.should_stop, drop_on_timeout=False))
            if not lagging:
                break
            if left <= 0:
                rospy.logerr('video time: %s never answered within %.0f s; starting without waiting for them'
                             % (', '.join(lagging), timeout_s))
                self.sync.drop(lagging)
                self.clock_sync.drop(lagging)
                break
        # Probes that went unanswered while the chain connected are not timeouts of the replay.
        self.sync.timeouts.clear()
        self.clock_sync.timeouts.clear()
        return lagging if not self.should_stop() else []

    def stats(self):
        """Timeouts per topic so far (dict)."""
        counts = dict(self.sync.timeouts)
        counts.update(self.clock_sync.timeouts)
        return counts
