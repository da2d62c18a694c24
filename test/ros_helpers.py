"""Helpers shared by the rostest nodes (imported from test/, which rostest puts on sys.path)."""

import threading

import rospy


class Collector:
    """Subscribes to a topic and keeps every message until taken (thread-safe)."""

    def __init__(self, topic, cls):
        self.lock = threading.Lock()
        self.msgs = []
        rospy.Subscriber(topic, cls, self._cb, queue_size=100)

    def _cb(self, msg):
        with self.lock:
            self.msgs.append(msg)

    def take(self):
        """The messages received since the last take()."""
        with self.lock:
            out, self.msgs = self.msgs, []
        return out
