"""Node health for ``/diagnostics``, without ROS: event rates, ages, and a status value.

Nodes count what they receive and send with :class:`EventRate` and describe themselves
as a :class:`Status`; the ROS glue (``sk_tracking.ros.diagnostics``) publishes it through
diagnostic_updater. The levels are diagnostic_msgs/DiagnosticStatus's numbers.
"""

import collections
import threading
import time
from typing import Callable, Deque, Optional

OK, WARN, ERROR = 0, 1, 2

Status = collections.namedtuple('Status', ['level', 'message', 'values'])
Status.__doc__ = """What a node reports about itself.

Attributes:
    level: :data:`OK`, :data:`WARN` or :data:`ERROR`.
    message: one line ("moving", "stopped (no gesture for 0.50 s)").
    values: list of (key, value) pairs; values are formatted as strings by the glue.
"""

#: At most this many events are kept per rate (a flood must not grow memory).
MAX_EVENTS = 10000


class EventRate:
    """The rate of events over the last ``window_s`` seconds, and the age of the newest.

    Args:
        window_s: how far back events count, > 0.
        clock: callable returning monotonic seconds (the node passes the wall clock, so
            the rates mean the same whatever /clock does).

    Thread-safe: a subscriber thread may ``tick`` while a diagnostics thread reads.
    """

    def __init__(self, window_s: float = 5.0, clock: Callable[[], float] = time.monotonic) -> None:
        if not window_s > 0:
            raise ValueError('window_s must be > 0, got %r' % (window_s,))
        self.window_s = float(window_s)
        self._clock = clock
        self._times: Deque[float] = collections.deque(maxlen=MAX_EVENTS)
        self._lock = threading.Lock()
        self._newest: Optional[float] = None
        self.count = 0

    def tick(self, now: Optional[float] = None) -> None:
        """Records one event at ``now`` (default: the clock)."""
        with self._lock:
            self._newest = self._clock() if now is None else now
            self._times.append(self._newest)
            self.count += 1

    def _trim_locked(self, now: float) -> None:
        while self._times and self._times[0] < now - self.window_s:
            self._times.popleft()

    def rate_hz(self, now: Optional[float] = None) -> float:
        """Events per second between the oldest and newest event of the window; 0 with fewer than 2."""
        with self._lock:
            now = self._clock() if now is None else now
            self._trim_locked(now)
            if len(self._times) < 2 or self._times[-1] <= self._times[0]:
                return 0.0
            return (len(self._times) - 1) / (self._times[-1] - self._times[0])

    def age_s(self, now: Optional[float] = None) -> Optional[float]:
        """Seconds since the newest event, or None when there was none."""
        with self._lock:
            if self._newest is None:
                return None
            now = self._clock() if now is None else now
            return max(now - self._newest, 0.0)


def format_age(age_s: Optional[float]) -> str:
    """An age for a status value: seconds with two decimals, "never" for None."""
    return 'never' if age_s is None else '%.2f' % age_s
