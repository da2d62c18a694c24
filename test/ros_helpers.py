"""Helpers shared by the rostest nodes (imported from test/, which rostest puts on sys.path).

Tests wait for a state, never for the machine's speed: instead of sleeping a fixed time and
then counting messages, rows or frames, they poll with :func:`wait_for` until the expected
state holds, with a deadline generous enough for a slow, busy machine (``DEADLINE_S``).
A correct program reaches the state sooner on a fast machine; only a wrong one waits out
the deadline, and the failure then says what was awaited and what was last seen.
"""

import threading
import time
import xmlrpc.client

import rosgraph
import rospy
from rosgraph_msgs.msg import Log

#: Default deadline of a wait: long enough for a 2-core machine running the suite beside
#: two busy processes; a passing test never waits it out.
DEADLINE_S = 30.0


def _short(value, limit=300):
    text = repr(value)
    return text if len(text) <= limit else text[:limit] + '... (%d chars)' % len(text)


def wait_for(observe, until=bool, timeout_s=DEADLINE_S, what='the expected state', period_s=0.05):
    """Polls ``observe()`` until ``until(state)`` holds, and returns that state.

    Args:
        observe: callable returning the current state (a count, a list, a file's rows...).
        until: predicate on the state; the default accepts any truthy state.
        timeout_s: wall-clock deadline in seconds (wall clock, so a stalled ``/clock``
            cannot stretch it).
        what: what is awaited, for the failure message ("1000 rows in test.csv").
        period_s: polling period in seconds.

    Returns:
        The first observed state for which ``until`` is true.

    Raises:
        AssertionError: the deadline passed or ROS shut down first; the message names
            ``what`` and the last state observed.
    """
    deadline = time.monotonic() + timeout_s
    while True:
        state = observe()
        if until(state):
            return state
        if time.monotonic() >= deadline:
            raise AssertionError('timed out after %.0f s waiting for %s; last saw %s'
                                 % (timeout_s, what, _short(state)))
        if rospy.is_shutdown():
            raise AssertionError('ROS shut down while waiting for %s; last saw %s' % (what, _short(state)))
        time.sleep(period_s)


def wait_for_connections(endpoint, n=1, timeout_s=DEADLINE_S):
    """Waits until a rospy Publisher (Subscriber) has ``n`` subscribers (publishers) connected.

    Raises:
        AssertionError: naming the topic and the connections last counted.
    """
    wait_for(endpoint.get_num_connections, lambda got: got >= n, timeout_s,
             '%d connection(s) on %s' % (n, endpoint.resolved_name))


class Collector:
    """Subscribes to a topic and keeps every message until taken (thread-safe)."""

    def __init__(self, topic, cls):
        self.lock = threading.Lock()
        self.msgs = []
        self.topic = topic
        self.sub = rospy.Subscriber(topic, cls, self._cb, queue_size=100)

    def _cb(self, msg):
        with self.lock:
            self.msgs.append(msg)

    def take(self):
        """The messages received since the last take()."""
        with self.lock:
            out, self.msgs = self.msgs, []
        return out

    def messages(self):
        """A copy of the messages received since the last take(), which stay kept."""
        with self.lock:
            return list(self.msgs)

    def wait_for(self, until, what, timeout_s=DEADLINE_S):
        """Waits until ``until(messages since the last take())`` holds; returns those messages.

        Raises:
            AssertionError: naming ``what``, the topic and the messages last seen.
        """
        return wait_for(self.messages, until, timeout_s, '%s on %s' % (what, self.topic))


def publishers_of(topic):
    """The nodes the master lists as publishing ``topic`` (resolved name)."""
    publishers, _, _ = rosgraph.Master(rospy.get_name()).getSystemState()
    return next((nodes for name, nodes in publishers if name == topic), [])


def messages_taken(node, topic):
    """How many ``topic`` messages ``node``'s subscription has taken off the wire so far.

    From the node's own bus statistics (XML-RPC getBusStats). rospy counts a message
    there only once it is past the subscriber's queue_size trimming, so a counted message
    reaches the callback (in order, on the connection's thread) unless the node stops:
    a newer message published after it cannot displace it any more.
    """
    uri = rosgraph.Master(rospy.get_name()).lookupNode(node)
    code, status, stats = xmlrpc.client.ServerProxy(uri).getBusStats(rospy.get_name())
    if code != 1:
        raise AssertionError('getBusStats of %s failed: %s' % (node, status))
    _, subscriptions, _ = stats
    return sum(conn[2] for name, conns in subscriptions if name == topic for conn in conns)


def publish_taken(pub, msg, node, timeout_s=DEADLINE_S):
    """Publishes ``msg`` and waits until ``node`` has taken it in (see :func:`messages_taken`).

    Nodes that keep only the newest frame (queue_size 1) drop frames sent faster than
    they run; sending each frame only once the previous one is in makes "N frames" mean
    N frames seen, on any machine.
    """
    topic = pub.resolved_name
    before = messages_taken(node, topic)
    pub.publish(msg)
    return wait_for(lambda: messages_taken(node, topic), lambda n: n > before, timeout_s,
                    '%s to take in the next message on %s (had %d)' % (node, topic, before))


class RosoutLog:
    """Every node's log lines from /rosout, to wait for a line a node under test logs."""

    def __init__(self):
        self.lock = threading.Lock()
        self.records = []
        self.sub = rospy.Subscriber('/rosout', Log, self._on_log, queue_size=1000)

    def _on_log(self, msg):
        with self.lock:
            self.records.append((msg.name, msg.msg))

    def lines(self, node):
        """The lines logged by ``node`` (a node name, e.g. ``/listener``) so far."""
        with self.lock:
            return [text for name, text in self.records if name == node]

    def wait_connected(self, node, timeout_s=DEADLINE_S):
        """Waits until /rosout is connected to ``node`` and every other node publishing it.

        Lines logged before the connection are lost (apart from rospy's latched last line).
        """
        def state():
            nodes = publishers_of('/rosout')
            return node in nodes, self.sub.get_num_connections(), len(nodes)
        wait_for(state, lambda got: got[0] and got[1] >= got[2], timeout_s,
                 '/rosout connected to %s (listed, connections, publishers)' % node)

    def mark(self, node):
        """How many lines ``node`` has logged so far: pass it as ``after`` to wait for a new one."""
        return len(self.lines(node))

    def wait_for_line(self, node, text, timeout_s=DEADLINE_S, after=0):
        """Waits until ``node`` logs a line containing ``text`` (among its lines from index
        ``after`` on, see :meth:`mark`); returns those lines."""
        return wait_for(lambda: self.lines(node)[after:], lambda lines: any(text in line for line in lines),
                        timeout_s, '%s to log "%s"' % (node, text))
