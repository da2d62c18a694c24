"""Timeouts that stop what moves: the watchdog, and robot control's wall-clock backstop."""

import math
import time
from typing import Callable, Optional

from sk_tracking.core.config_files import brief

#: How far a clock may read earlier than the last sign of life before the watchdog takes
#: it for a clock that went back (a bag looped, a replay restarted) and expires: /clock
#: and an input travel on different connections, so an input stamped with its frame's
#: time may arrive a little before that frame's /clock message.
BACKWARD_TOLERANCE_S = 0.25

#: A clock: callable returning seconds (monotonic, or ROS time in video time).
Clock = Callable[[], float]


class Watchdog:
    """Says whether the last sign of life is older than a timeout.

    Args:
        timeout_s: how long silence is tolerated, a finite number > 0 (an infinite
            timeout would never expire: a watchdog that is switched off).
        clock: callable returning seconds (monotonic).

    Raises:
        ValueError: ``timeout_s`` is not a finite number > 0.
    """

    def __init__(self, timeout_s: float, clock: Clock = time.monotonic):
        if isinstance(timeout_s, bool) or not isinstance(timeout_s, (int, float)) \
                or not (math.isfinite(timeout_s) and timeout_s > 0):
            raise ValueError('timeout_s must be a finite number > 0, got %s' % brief(timeout_s))
        self.timeout_s = timeout_s
        self._clock = clock
        self._last: Optional[float] = None

    def feed(self, now: Optional[float] = None) -> None:
        """Records a sign of life at ``now`` (default: the clock)."""
        self._last = self._clock() if now is None else now

    def expired(self, now: Optional[float] = None) -> bool:
        """True when never fed, fed more than ``timeout_s`` ago, or when the clock reads
        more than :data:`BACKWARD_TOLERANCE_S` before the last feed (it went back: the
        sign of life belongs to a time that is gone)."""
        if self._last is None:
            return True
        now = self._clock() if now is None else now
        age_s = now - self._last
        return age_s > self.timeout_s or age_s < -BACKWARD_TOLERANCE_S

    def went_back(self, now: Optional[float] = None) -> bool:
        """True when the clock reads more than :data:`BACKWARD_TOLERANCE_S` before the last feed."""
        if self._last is None:
            return False
        now = self._clock() if now is None else now
        return now - self._last < -BACKWARD_TOLERANCE_S

    def deadline(self) -> Optional[float]:
        """The clock time after which it is expired (None when never fed)."""
        return None if self._last is None else self._last + self.timeout_s

    def age_s(self, now: Optional[float] = None) -> Optional[float]:
        """Seconds since the last feed on this watchdog's clock (None when never fed)."""
        if self._last is None:
            return None
        return (self._clock() if now is None else now) - self._last


class Backstop:
    """Stops a base on the wall clock when its commands stop, whatever ROS time does.

    In video time robot control's watchdog counts ROS time, which stands still when
    ``/clock`` stalls (its publisher died mid-replay): the watchdog then never expires
    and a base would keep its last command. The backstop counts wall time instead: when
    nothing fed it for ``timeout_s`` while the base moves, :meth:`due` says a zero must go
    out, then ``repeats`` - 1 more zeros one ``period_s`` apart (wall time too, since ROS
    time may not move at all), as an ordinary stop sends ``stop_repeats`` zeros.

    Args:
        timeout_s: wall-clock silence after which the base stops, a finite number > 0.
        repeats: zeros sent per stop (>= 1).
        period_s: wall-clock spacing of those zeros (> 0).
        clock: callable returning wall-clock monotonic seconds.

    Raises:
        ValueError: on a timeout that is not a finite number > 0.
    """

    def __init__(self, timeout_s: float, repeats: int = 1, period_s: float = 0.05, clock: Clock = time.monotonic):
        self._dog = Watchdog(timeout_s, clock)
        self.timeout_s = self._dog.timeout_s
        self.repeats = max(int(repeats), 1)
        self.period_s = float(period_s)
        self._clock = clock
        self._zeros_left = 0
        self._last_zero_s: Optional[float] = None
        self.fired = False  # a stop of the backstop's is in force (until the next feed)

    def feed(self, now: Optional[float] = None) -> None:
        """A command arrived (a gesture): the backstop is armed again."""
        self._dog.feed(now)
        self.fired = False
        self._zeros_left = 0

    def due(self, moving: bool, now: Optional[float] = None) -> bool:
        """True when a zero must be sent now.

        Args:
            moving: whether the base's command (or the last one sent) is not zero.
        """
        now = self._clock() if now is None else now
        if not self._dog.expired(now):
            return False
        if moving:
            self.fired = True
            self._zeros_left = self.repeats - 1
            self._last_zero_s = now
            return True
        if self.fired and self._zeros_left > 0 and self._last_zero_s is not None and \
                now - self._last_zero_s >= self.period_s:
            self._zeros_left -= 1
            self._last_zero_s = now
            return True
        return False

    def age_s(self, now: Optional[float] = None) -> Optional[float]:
        """Wall seconds since the last feed (None when never fed)."""
        return self._dog.age_s(now)
