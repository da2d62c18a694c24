"""``/diagnostics`` for the nodes through diagnostic_updater, on the wall clock.

Every status of every node is named one way, ``<node>: <what>`` (:func:`status_name`:
the node's name without its leading slash, then lower-case words, e.g. ``mediapipe:
perception``, ``robot_control: velocity output``) and carries a real ``hardware_id`` (the
camera device, the video file's name, the image topic, the output topic, the simulated
device), never diagnostic_updater's "none". Each node gives one or more status callables
returning ``sk_tracking.core.health.Status``; :class:`Diagnostics` publishes them once a
second (diagnostic_updater's default period) from its own thread, sleeping in wall time:
``Updater.update()`` counts ROS time and so would fall silent with the rest of a
video-time replay when ``/clock`` stalls, which is exactly when a status is wanted.

There is no diagnostic aggregator here to mark a dead node's status stale: a node killed
with SIGKILL simply stops publishing. Every status goes out once a second, so a status
whose newest message is several seconds old belongs to a node that is gone (README,
"Node health").
"""

import re
import threading

import diagnostic_updater
import rospy
from diagnostic_msgs.msg import DiagnosticArray

from sk_tracking.core.errors import ConfigurationError

#: diagnostic_updater's default publishing period.
PERIOD_S = 1.0
#: What a status is about: lower-case words (letters and digits) separated by one space.
WHAT_PATTERN = re.compile(r'^[a-z][a-z0-9]*( [a-z0-9]+)*$')
#: A whole status name: ``<node>: <what>``, the node's name as ROS spells it without the leading slash.
NAME_PATTERN = re.compile(r'^[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*: [a-z][a-z0-9]*( [a-z0-9]+)*$')
#: Hardware ids that say nothing (diagnostic_updater's placeholder for software-only nodes).
EMPTY_HARDWARE_IDS = ('', 'none')


class DiagnosticsError(ConfigurationError):
    """A status name or hardware id that does not follow the one convention (a bug in a node)."""


def status_name(what, node_name=None):
    """The one spelling of a status name: ``<node>: <what>``.

    Args:
        what: lower-case words ("perception", "velocity output").
        node_name: the node's resolved name; None: this node's (``rospy.get_name()``).

    Raises:
        DiagnosticsError: for a ``what`` that is not lower-case words.
    """
    if not isinstance(what, str) or not WHAT_PATTERN.match(what):
        raise DiagnosticsError('a diagnostic status is named by lower-case words, got %r' % (what,))
    node = (rospy.get_name() if node_name is None else node_name).lstrip('/')
    return '%s: %s' % (node, what)


def check_hardware_id(hardware_id):
    """``hardware_id`` stripped, refused when it says nothing ("" or "none")."""
    value = hardware_id.strip() if isinstance(hardware_id, str) else ''
    if value.lower() in EMPTY_HARDWARE_IDS:
        raise DiagnosticsError('a diagnostic status needs a real hardware_id (the device, file or topic '
                               'it is about), got %r' % (hardware_id,))
    return value


class _Updater(diagnostic_updater.Updater):
    """diagnostic_updater's Updater with the task names already complete (:func:`status_name`)."""

    def publish(self, msg):
        statuses = msg if isinstance(msg, list) else [msg]
        for status in statuses:
            status.hardware_id = status.hardware_id or self.hwid
        array = DiagnosticArray(status=statuses)
        array.header.stamp = rospy.Time.now()
        self.publisher.publish(array)


class Diagnostics:
    """Publishes statuses on /diagnostics as ``<node name>: <what>``.

    Args:
        tasks: list of (what, callable -> Status); ``what`` in lower-case words.
        hardware_id: what the node's statuses are about (never "" or "none").
        period_s: wall-clock seconds between updates.

    Raises:
        DiagnosticsError: a ``what`` or the ``hardware_id`` breaks the convention.
    """

    def __init__(self, tasks, hardware_id, period_s=PERIOD_S):
        hardware_id = check_hardware_id(hardware_id)
        names = [(status_name(what), status_fn) for what, status_fn in tasks]
        self.updater = _Updater()
        self.updater.setHardwareID(hardware_id)
        for name, status_fn in names:
            self.updater.add(name, lambda stat, fn=status_fn: _fill(stat, fn()))
        self.period_s = period_s
        self._stopped = threading.Event()
        self._thread = threading.Thread(target=self._loop, name='diagnostics', daemon=True)
        self._thread.start()

    def stop(self):
        """No more updates (the node's work is over)."""
        self._stopped.set()

    def update_now(self):
        """Publishes every status at once (a node about to exit on an error says so first)."""
        try:
            self.updater.force_update()
        except rospy.ROSException:
            pass  # shutting down: the publisher is closed

    def _loop(self):
        while not rospy.core.is_shutdown_requested():
            if self._stopped.wait(self.period_s) or rospy.core.is_shutdown_requested():
                return
            try:
                self.updater.force_update()
            except rospy.ROSException:
                return  # the publisher closed under us at shutdown


def _fill(stat, status):
    stat.summary(status.level, status.message)
    for key, value in status.values:
        stat.add(key, value)
    return stat
