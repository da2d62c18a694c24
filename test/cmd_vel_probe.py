"""Helpers for the robot control rostest nodes: record Twists with arrival times, send gestures."""

import threading
import time

import rospy
from geometry_msgs.msg import Twist

from sk_tracking.msg import Gesture

TOPICS = ('cmd_vel', '/summit_xl_control/cmd_vel')
#: Upper bound on how late a stop may come after its cause (timeout, nobody, shutdown) in
#: a test: generous, for a busy 2-core machine; proves a stop, not a speed. How fast stops
#: really are is measured by make bench (tools/bench_stops.py).
STOP_BOUND_S = 5.0


def is_zero(twist):
    return (twist.linear.x, twist.linear.y, twist.linear.z,
            twist.angular.x, twist.angular.y, twist.angular.z) == (0.0,) * 6


class TwistProbe:
    """Records (wall time, Twist) for every message on each topic."""

    def __init__(self, topics=TOPICS):
        self.lock = threading.Lock()
        self.received = {topic: [] for topic in topics}
        self.subscribers = [rospy.Subscriber(topic, Twist, self._on_twist, callback_args=topic, queue_size=100)
                            for topic in topics]

    def _on_twist(self, msg, topic):
        with self.lock:
            self.received[topic].append((time.monotonic(), msg))

    def clear(self):
        with self.lock:
            for values in self.received.values():
                del values[:]

    def messages(self, topic):
        with self.lock:
            return list(self.received[topic])

    def last(self, topic):
        """The last (time, Twist) received on ``topic``, or None."""
        with self.lock:
            values = self.received[topic]
            return values[-1] if values else None

    def wait_stopped(self, topics=TOPICS, timeout_s=30.0):
        """Waits until the last Twist on every topic (if any came) is zero."""
        from ros_helpers import wait_for
        wait_for(lambda: [self.last(topic) for topic in topics],
                 lambda got: all(hit is None or is_zero(hit[1]) for hit in got), timeout_s,
                 'a stopped base (last Twist zero) on %s' % ', '.join(topics))

    def wait_quiet(self, topic, quiet_s=1.0, timeout_s=30.0):
        """Waits until ``topic`` has had no message for ``quiet_s``: a node that keeps
        publishing never gets there, a silent one does as soon as ``quiet_s`` has passed."""
        from ros_helpers import wait_for

        def silence_s():
            hit = self.last(topic)
            return time.monotonic() - hit[0] if hit else float('inf')
        wait_for(silence_s, lambda s: s >= quiet_s, timeout_s, '%.1f s without a message on %s' % (quiet_s, topic))

    def wait_for(self, predicate, topic, timeout_s, after_s=0.0):
        """First (time, Twist) on ``topic`` received after ``after_s`` with predicate true, or None."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and not rospy.is_shutdown():
            for stamp, msg in self.messages(topic):
                if stamp >= after_s and predicate(msg):
                    return stamp, msg
            time.sleep(0.01)
        return None


def gesture(name, action, probability=0.9):
    msg = Gesture()
    msg.header.stamp = rospy.Time.now()
    msg.name, msg.action, msg.probability, msg.source = name, action, probability, 'rostest'
    return msg


class GestureSender:
    """Publishes one gesture at a fixed rate from a thread until stopped."""

    def __init__(self, rate_hz=20.0):
        self.pub = rospy.Publisher('gesture', Gesture, queue_size=10)
        self.period_s = 1.0 / rate_hz
        self.thread = None
        self.running = threading.Event()
        self.last_sent_s = None

    def wait_for_subscriber(self, timeout_s=10.0):
        deadline = time.monotonic() + timeout_s
        while self.pub.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        return self.pub.get_num_connections() > 0

    def start(self, name, action):
        self.stop()
        self.running.set()
        self.thread = threading.Thread(target=self._loop, args=(name, action), daemon=True)
        self.thread.start()

    def stop(self):
        """Stops sending; returns the wall time of the last gesture sent."""
        if self.thread is not None:
            self.running.clear()
            self.thread.join()
            self.thread = None
        return self.last_sent_s

    def _loop(self, name, action):
        while self.running.is_set() and not rospy.is_shutdown():
            self.pub.publish(gesture(name, action))
            self.last_sent_s = time.monotonic()
            time.sleep(self.period_s)
