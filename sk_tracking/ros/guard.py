"""The ROS side of the safety layer: a mover's guard ticked from a wall-clock thread, and
its last zero sent on shutdown without waiting on ROS time.

Why not rospy.Timer: under ``use_sim_time`` a Timer sleeps on ROS time, so a stalled
``/clock`` stops it (nothing ever sends the zero), and ``/clock`` going back raises
``ROSTimeMovedBackwardsException`` inside its thread, which dies with the last command
in force. This loop sleeps on the wall clock and reads ROS time only as a number.
"""

import threading
import time

import rospy

from sk_tracking.control.safety import effective_stamp

#: rospy publishes asynchronously: after the last zero a node waits this long (wall
#: time) before it goes, so the zero leaves.
SHUTDOWN_FLUSH_S = 0.3
#: Never spin without sleeping, even when a tick is due at once.
MIN_SLEEP_S = 0.001


def ros_clock():
    """The clock a mover's watchdog counts: ROS time (seconds) under use_sim_time, else monotonic."""
    return rospy.get_time if rospy.get_param('/use_sim_time', False) else time.monotonic


def input_time(stamp):
    """An input message's time on the mover's clock: its header stamp under use_sim_time
    (a stamp in the future, or none, counts as now), the monotonic clock otherwise."""
    if not rospy.get_param('/use_sim_time', False):
        return time.monotonic()
    return effective_stamp(stamp.to_sec(), rospy.get_time())


def throttled_warn(period_s=2.0):
    """A warn callable for guards: throttled, and silent once shutdown is requested (each
    rosout line then would ask the master for a parameter with the node's own address)."""
    def warn(message):
        if not rospy.core.is_shutdown_requested():
            rospy.logwarn_throttle(period_s, message)
    return warn


class GuardLoop:
    """Ticks a guard from a wall-clock thread and sends its last word on shutdown.

    Build it before the node subscribes to its input: its shutdown hook is then in place
    before anything can make the node move (a node whose input is connected has it).

    Args:
        guard: a :class:`sk_tracking.control.guards.VelocityGuard` (anything with
            ``tick``, ``check_backstop``, ``seconds_to_next_tick`` and ``shutdown``).
        tick: what one tick does (default ``guard.tick``); a node whose target changes
            with time (a sway, an averaging window) sets it here first.
        on_shutdown: called after ``guard.shutdown()`` (e.g. land a drone); must not wait
            on ROS time.
        on_start: called first on the loop's thread (a node's start-up log line: logging
            from the main thread can deadlock with rospy's SIGTERM handler, which also
            calls the master, so a node's main thread should only wait in rospy.spin()).
        name: the thread's name.
    """

    def __init__(self, guard, tick=None, on_shutdown=None, on_start=None, name='guard'):
        self.guard = guard
        self._tick = tick or guard.tick
        self._on_shutdown = on_shutdown
        self._on_start = on_start
        self._thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self._stopped = threading.Event()
        rospy.on_shutdown(self.shutdown)

    def start(self):
        self._thread.start()
        return self

    def _loop(self):
        if self._on_start is not None and not rospy.is_shutdown():
            self._on_start()
        while not rospy.is_shutdown() and not self._stopped.is_set():
            self._tick()
            self.guard.check_backstop()
            time.sleep(max(self.guard.seconds_to_next_tick(), MIN_SLEEP_S))

    def shutdown(self):
        """The last zero (once), then a wall-clock pause so it leaves. Runs as a rospy
        shutdown hook, before rospy closes the publishers."""
        if self._stopped.is_set():
            return
        self._stopped.set()
        self.guard.shutdown()
        if self._on_shutdown is not None:
            self._on_shutdown()
        time.sleep(SHUTDOWN_FLUSH_S)
