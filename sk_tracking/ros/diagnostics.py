"""``/diagnostics`` for the nodes through diagnostic_updater, on the wall clock.

Each node gives one or more status callables returning ``sk_tracking.core.health.Status``;
:class:`Diagnostics` publishes them once a second (diagnostic_updater's default period)
from its own thread, sleeping in wall time: ``Updater.update()`` counts ROS time and so
would fall silent with the rest of a video-time replay when ``/clock`` stalls, which is
exactly when a status is wanted.
"""

import threading
import time

import diagnostic_updater
import rospy

#: diagnostic_updater's default publishing period.
PERIOD_S = 1.0


class Diagnostics:
    """Publishes statuses on /diagnostics as ``<node name>: <task name>``.

    Args:
        tasks: list of (name, callable -> Status).
        hardware_id: diagnostic_updater's hardware id ("none" for software-only nodes,
            as diagnostic_updater asks).
        period_s: wall-clock seconds between updates.
    """

    def __init__(self, tasks, hardware_id='none', period_s=PERIOD_S):
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID(hardware_id)
        for name, status_fn in tasks:
            self.updater.add(name, lambda stat, fn=status_fn: _fill(stat, fn()))
        self.period_s = period_s
        self._thread = threading.Thread(target=self._loop, name='diagnostics', daemon=True)
        self._thread.start()

    def _loop(self):
        while not rospy.core.is_shutdown_requested():
            time.sleep(self.period_s)
            if rospy.core.is_shutdown_requested():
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
