"""The guards of the one safety layer: the output stage between a mover's decisions and its
command topic (the limits and parameter readers they take are in
:mod:`sk_tracking.control.safety`).

* :class:`VelocityGuard` — velocity commands (a base, a fall sway, an rc-car, a gimbal, a
  drone, the velocity mux's output).
* :class:`TargetGuard` — position targets (a pan-tilt, an arm).

The ROS side (:class:`sk_tracking.ros.guard.GuardLoop`) ticks a guard from a wall-clock
thread and sends its last word on shutdown.
"""

import math
import threading
import time
from typing import Any, Callable, Optional, Sequence, Tuple

from sk_tracking.control.safety import (PERIOD_TOLERANCE, URGENT_STOP_INTERVAL_S, SafetyError, check_bounded,
                                        check_timing, clock_went_back)
from sk_tracking.control.watchdog import Backstop, Clock, Watchdog

#: A command or target: one float per axis or joint.
Values = Tuple[float, ...]


def _step(current: float, target: float, max_delta: float) -> float:
    delta = target - current
    if delta > max_delta:
        return current + max_delta
    if delta < -max_delta:
        return current - max_delta
    return target


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


class VelocityGuard:
    """The output stage of a velocity command: what every mover of speeds sends through.

    The node sets a target (:meth:`command` on an input, :meth:`set_target` for a
    target that changes with time, like a sway) and calls :meth:`tick` whenever
    :meth:`seconds_to_next_tick` says (at least ``rate_hz`` times a second) and
    :meth:`check_backstop` from a wall-clock loop (:class:`sk_tracking.ros.guard.GuardLoop`
    does both). The guard then:

    * publishes the command at most ``rate_hz`` times a second: a change goes out at
      once when the last command is at least a period old, else as soon as it is; while
      moving the command repeats once per period. A stop while moving skips the cap, at
      most once per :data:`URGENT_STOP_INTERVAL_S`;
    * clamps every axis to its limit (and ramps by ``accel_limits`` per second when
      given; stopping is never ramped); a non-finite target is dropped as a zero;
    * stops (zero) when nothing fed it for ``timeout_s`` on ``clock``, when ``clock``
      runs backwards, when nothing fed it for ``sync_timeout_s`` of wall time (the
      backstop, whatever ``clock`` does), and for good after :meth:`shutdown`;
    * sends ``stop_repeats`` zeros after motion ends, then stays silent so another
      source may use the topic; it never publishes before the first motion.

    Args:
        publish: callable taking a tuple of floats (one per axis).
        limits: the limit on |value| of each axis (> 0, finite).
        timeout_s, rate_hz, stop_repeats, sync_timeout_s: the timing settings (within
            :data:`TIMING_LIMITS`).
        accel_limits: per axis, the largest change per second (None: no ramp).
        clock: callable returning seconds (ROS time in video time).
        wall_clock: callable returning monotonic wall seconds (the backstop).
        warn: callable taking a message (the node passes a throttled logger).
        input_name: what feeds it, for the stop reasons ("no gesture for 0.50 s").

    Raises:
        SafetyError: a limit or timing setting out of its bounds.
    """

    def __init__(self, publish: Callable[[Values], Any], limits: Sequence[float], timeout_s: float = 0.5,
                 rate_hz: float = 20.0, stop_repeats: int = 3, sync_timeout_s: float = 2.0,
                 accel_limits: Optional[Sequence[float]] = None, clock: Clock = time.monotonic,
                 wall_clock: Clock = time.monotonic, warn: Optional[Callable[[str], Any]] = None,
                 input_name: str = 'input'):
        self.input_name = input_name
        self.limits = [check_bounded('limit', value, 0.0, 1e9) for value in limits]
        self.axes = len(self.limits)
        self.zero = (0.0,) * self.axes
        self.accel_limits = None if accel_limits is None else [float(a) for a in accel_limits]
        self.period_s = 1.0 / check_timing('rate_hz', rate_hz)
        self.stop_repeats = check_timing('stop_repeats', stop_repeats)
        self.watchdog = Watchdog(check_timing('timeout_s', timeout_s), clock)
        self.backstop = Backstop(check_timing('sync_timeout_s', sync_timeout_s), self.stop_repeats,
                                 self.period_s, wall_clock)
        self._publish = publish
        self._clock = clock
        self._warn = warn or (lambda message: None)
        self.lock = threading.RLock()
        self._target = self.zero
        self._output = self.zero
        self._last_publish_s: Optional[float] = None
        self._last_urgent_stop_s: Optional[float] = None
        self._zeros_left = 0
        self.halted = False
        self.published = 0  # commands handed to publish, for health and tests
        self.stop_reason = 'not started'

    # --- input -------------------------------------------------------------------------

    def feed(self, now: Optional[float] = None) -> None:
        """A sign of life from the input at ``now`` (default: the clock)."""
        with self.lock:
            self.watchdog.feed(self._clock() if now is None else now)
            self.backstop.feed()

    def set_target(self, values: Sequence[float], reason: str = 'zero', now: Optional[float] = None) -> bool:
        """Sets the command (before limits) without feeding the watchdog or publishing.

        Returns:
            True when the target changed.
        """
        with self.lock:
            return self._set_target_locked(values, reason, now)

    def command(self, values: Sequence[float], reason: str = 'zero', now: Optional[float] = None) -> None:
        """An input's command: feeds the watchdog, sets the target, publishes a change at once.

        Args:
            values: one float per axis (zeros for a stop).
            reason: why, when the command is a stop (for health and logs).
            now: the input's time (default: the clock).
        """
        with self.lock:
            now = self._clock() if now is None else now
            self.watchdog.feed(now)
            self.backstop.feed()
            changed = self._set_target_locked(values, reason, now)
        if changed:
            self.tick(now)

    def stop(self, reason: str, now: Optional[float] = None) -> None:
        """Stops now (zero target, published at once within the rules); feeds nothing."""
        with self.lock:
            changed = self._set_target_locked(self.zero, reason, now)
        if changed:
            self.tick(now)

    def _set_target_locked(self, values: Sequence[float], reason: str, now: Optional[float]) -> bool:
        values = tuple(float(v) for v in values)
        if len(values) != self.axes:
            raise ValueError('expected %d values, got %d' % (self.axes, len(values)))
        if not all(math.isfinite(v) for v in values):
            self._warn('dropping a non-finite command %s: stopping' % (values,))
            values, reason = self.zero, 'non-finite command'
        if self.halted:
            return False
        before = self._target
        if values == self.zero and before != self.zero:
            self.stop_reason = reason
        self._target = values
        return self._target != before

    def ensure_stop_sent(self) -> None:
        """Makes sure at least one zero goes out at the next tick (an explicit stop)."""
        with self.lock:
            self._zeros_left = max(self._zeros_left, 1)

    # --- output ------------------------------------------------------------------------

    def tick(self, now: Optional[float] = None) -> Optional[Values]:
        """Publishes the command if one is due (see the class docstring).

        Returns:
            The command in force after the call: the tuple just published, or the last
            one when the rate cap holds a new one back; None when silent (stopped, its
            zeros sent).
        """
        with self.lock:
            now = self._clock() if now is None else now
            if self.halted:
                return None
            if self._last_publish_s is not None and clock_went_back(now, self._last_publish_s):
                # The clock ran backwards (a bag looped, a replay restarted): stop, and let
                # the rate cap count from the new time instead of the old one.
                if self._target != self.zero:
                    self._warn('the clock went back %.3f s: stopping' % (self._last_publish_s - now))
                    self._set_target_locked(self.zero, 'the clock went back', now)
                self._last_publish_s = None
                self._last_urgent_stop_s = None
            if self._target != self.zero and self.watchdog.expired(now):
                self._set_target_locked(self.zero, 'the clock went back' if self.watchdog.went_back(now)
                                        else 'no %s for %.2f s' % (self.input_name, self.watchdog.timeout_s), now)
            if self._last_publish_s is not None and \
                    now - self._last_publish_s < self.period_s * (1.0 - PERIOD_TOLERANCE) and \
                    not self._urgent_stop_locked(now):
                return None if self._output == self.zero and self._zeros_left <= 0 else self._output
            if self._target == self.zero:
                out = self.zero  # stopping is never ramped
            elif self.accel_limits is None:
                out = self._target
            else:
                dt_s = self.period_s if self._last_publish_s is None else \
                    min(max(now - self._last_publish_s, 0.0), self.period_s)
                out = tuple(_step(o, t, a * dt_s) for o, t, a in zip(self._output, self._target, self.accel_limits))
            out = tuple(_clamp(v, limit) for v, limit in zip(out, self.limits))
            if out == self.zero:
                if self._zeros_left <= 0:
                    self._output = out
                    return None
                self._zeros_left -= 1
            else:
                self._zeros_left = self.stop_repeats
            self._output = out
            self._last_publish_s = now
            self._publish(out)
            self.published += 1
            return out

    def _urgent_stop_locked(self, now: float) -> bool:
        if self._target != self.zero or self._output == self.zero:
            return False
        if self._last_urgent_stop_s is not None and 0 <= now - self._last_urgent_stop_s < URGENT_STOP_INTERVAL_S:
            return False
        self._last_urgent_stop_s = now
        return True

    def seconds_to_next_tick(self, now: Optional[float] = None) -> float:
        """How long the caller may wait before the next :meth:`tick` (at most one period)."""
        with self.lock:
            now = self._clock() if now is None else now
            wait_s = self.period_s
            if self._last_publish_s is not None:
                wait_s = min(wait_s, self._last_publish_s + self.period_s - now)
            deadline = self.watchdog.deadline()
            if self._target != self.zero and deadline is not None:
                wait_s = min(wait_s, deadline - now)
            return min(max(wait_s, 0.0), self.period_s)

    def check_backstop(self, wall_now: Optional[float] = None) -> bool:
        """Stops when nothing fed the guard for ``sync_timeout_s`` of wall time.

        Call it from a wall-clock loop at least once per period: it publishes a zero at
        once, outside the rate cap (which counts ``clock``, the one that may have
        stalled), then ``stop_repeats`` - 1 more one period apart.

        Returns:
            True when it published a zero.
        """
        with self.lock:
            if self.halted or not self.backstop.due(self.moving, wall_now):
                return False
            if self.moving:
                self.stop_reason = 'no %s for %.1f s of wall time' % (self.input_name, self.backstop.timeout_s)
            self._target = self._output = self.zero
            self._zeros_left = 0
            self._publish(self.zero)
            self.published += 1
            return True

    def shutdown(self) -> None:
        """Stops for good: the target becomes zero and one zero is published now."""
        with self.lock:
            self.halted = True
            self._target = self._output = self.zero
            self._zeros_left = 0
            self.stop_reason = 'shutdown'
            self._publish(self.zero)  # outside the rate cap: the last word must go out
            self.published += 1

    def fresh(self, now: Optional[float] = None) -> bool:
        """True while the input is alive: fed within ``timeout_s`` on the clock (which has
        not gone back) and within ``sync_timeout_s`` of wall time."""
        with self.lock:
            now = self._clock() if now is None else now
            age_s = self.backstop.age_s()
            return not self.halted and not self.watchdog.expired(now) and \
                (age_s is not None and age_s <= self.backstop.timeout_s)

    # --- state -------------------------------------------------------------------------

    @property
    def moving(self) -> bool:
        """True while the target, or the last command published, is not zero."""
        with self.lock:
            return self._target != self.zero or self._output != self.zero

    @property
    def target(self) -> Values:
        with self.lock:
            return self._target

    @property
    def output(self) -> Values:
        with self.lock:
            return self._output


class TargetGuard:
    """The output stage of position targets (a pan-tilt's joints, an arm's joints).

    Every target is clamped into the joint limits; successive targets never move a joint
    faster than ``max_speed_radps`` (:meth:`limit` steps towards the wanted target, and
    :meth:`move_time_s` stretches a trajectory's duration); when the input goes quiet
    for ``timeout_s`` (on ``clock``, or ``sync_timeout_s`` of wall time, or the clock
    runs backwards) :meth:`fresh` says so and the node holds the last target.

    Args:
        bounds: per joint (lowest, highest) position in rad, finite, lowest < highest.
        max_speed_radps: joint speed limit (rad/s, > 0).
        timeout_s, sync_timeout_s, rate_hz: as for :class:`VelocityGuard` (the rate is
            how often a :class:`sk_tracking.ros.guard.GuardLoop` ticks it).
        clock, wall_clock: as for :class:`VelocityGuard`.

    Raises:
        SafetyError: a bad bound, speed or timeout.
    """

    def __init__(self, bounds: Sequence[Tuple[float, float]], max_speed_radps: float, timeout_s: float = 0.5,
                 sync_timeout_s: float = 2.0, rate_hz: float = 20.0, clock: Clock = time.monotonic,
                 wall_clock: Clock = time.monotonic):
        self.bounds = []
        for i, (low, high) in enumerate(bounds):
            low = check_bounded('joint %d lower limit' % i, low, -1e9, 1e9)
            high = check_bounded('joint %d upper limit' % i, high, -1e9, 1e9)
            if not low < high:
                raise SafetyError('joint %d limits must have lower < upper, got %g and %g' % (i, low, high))
            self.bounds.append((low, high))
        self.max_speed_radps = check_bounded('max_speed_radps', max_speed_radps, 0.0, 1e9)
        self.watchdog = Watchdog(check_timing('timeout_s', timeout_s), clock)
        self.backstop = Watchdog(check_timing('sync_timeout_s', sync_timeout_s), wall_clock)
        self.period_s = 1.0 / check_timing('rate_hz', rate_hz)
        self._clock = clock
        self.lock = threading.RLock()
        self._last: Optional[Tuple[float, Values]] = None  # (time s, targets) of the last target let through
        self.halted = False

    # What GuardLoop asks of a guard: a target device is ticked at its own rate, its
    # backstop is part of fresh(), and after shutdown it lets no new target through.

    def seconds_to_next_tick(self, now: Optional[float] = None) -> float:
        return self.period_s

    def check_backstop(self, wall_now: Optional[float] = None) -> bool:
        return False

    def tick(self, now: Optional[float] = None) -> None:
        return None

    def shutdown(self) -> None:
        with self.lock:
            self.halted = True

    def feed(self, now: Optional[float] = None) -> None:
        """A sign of life from the input."""
        with self.lock:
            self.watchdog.feed(self._clock() if now is None else now)
            self.backstop.feed()

    def fresh(self, now: Optional[float] = None) -> bool:
        """True while the input is alive (fed within both timeouts, the clock not gone back)."""
        with self.lock:
            now = self._clock() if now is None else now
            return not self.watchdog.expired(now) and not self.backstop.expired()

    def clamp(self, targets: Sequence[float]) -> Optional[Values]:
        """``targets`` inside the joint limits (a non-finite one becomes None: refuse)."""
        targets = [float(t) for t in targets]
        if len(targets) != len(self.bounds) or not all(math.isfinite(t) for t in targets):
            return None
        return tuple(min(max(t, low), high) for t, (low, high) in zip(targets, self.bounds))

    def limit(self, targets: Sequence[float], now: Optional[float] = None) -> Optional[Values]:
        """The next target to send: ``targets`` clamped, then at most ``max_speed_radps`` x
        the time since the last one away from it (the clock going back restarts the count).

        Returns:
            The tuple to publish, or None for a non-finite target or after
            :meth:`shutdown` (publish nothing).
        """
        with self.lock:
            now = self._clock() if now is None else now
            wanted = self.clamp(targets)
            if wanted is None or self.halted:
                return None
            if self._last is not None:
                last_s, last = self._last
                dt_s = now - last_s
                if dt_s < 0:
                    dt_s = 0.0  # the clock went back: no step larger than the next period's
                step = self.max_speed_radps * dt_s
                wanted = tuple(_step(o, t, step) for o, t in zip(last, wanted))
            self._last = (now, wanted)
            return wanted

    def move_time_s(self, start: Optional[Sequence[float]], goal: Sequence[float], move_s: float) -> float:
        """A trajectory's duration: ``move_s``, stretched so no joint of ``start`` -> ``goal``
        moves faster than ``max_speed_radps`` (``start`` None: the goal alone is checked)."""
        if start is None:
            return float(move_s)
        largest = max(abs(g - s) for s, g in zip(start, goal))
        return max(float(move_s), largest / self.max_speed_radps)
