"""The velocity multiplexer's arbitration, without rospy: several Twist sources, one base.

:class:`CmdVelMux` takes the messages of every input (:class:`MuxInput`: name, topic,
priority, timeout_s) and the state of every lock (:class:`MuxLock`) and decides what goes
out, as twist_mux describes its behaviour, with three differences that keep a base
still when something goes wrong:

- An input is *fresh* while its last message is younger than its ``timeout_s`` (a
  :class:`sk_tracking.control.watchdog.Watchdog`, which refuses an infinite timeout); a
  stale input, a dead publisher's above all, is ignored. The selected input is the
  fresh one with the highest priority; between equal priorities the one that became
  fresh last (a newcomer takes over until it stops; two equal sources never interleave).
- A held lock forces zero for every input at or below its priority: the selected
  input's messages then go out as zero Twists (a held base sees a fresh "stop", at the
  input's rate), and the first zero goes out as soon as the lock is taken. A lock with a
  ``timeout_s`` whose publisher falls silent (or was never heard) is held, as twist_mux
  does: a dead e-stop node stops the base. A lock without one keeps its last state (the
  fall alarm is latched and sent on change only) and is free until its first message.
- When every input is stale the output is zero, sent ``stop_repeats`` times, one period
  (``1 / rate_hz``) apart, then nothing (as robot control stops), so the base's own
  command timeout is not the only stop. twist_mux sends nothing then.

Output goes out only on the arrival of the selected input's messages, plus the stops:
never more than ``rate_hz`` a second (a faster input is thinned, the newest message
going out when the period is over), except that a stop of a moving base skips the wait,
at most once per :data:`sk_tracking.control.safety.URGENT_STOP_INTERVAL_S`. A message with
a NaN or infinite value is dropped (``warn`` says so; the node throttles it) and does not
count as a sign of life.

Every time is on ``clock`` (the node passes the wall clock, so a stalled or backwards
``/clock`` cannot keep a base moving); the caller calls :meth:`CmdVelMux.tick` whenever
:meth:`CmdVelMux.seconds_to_next_tick` says, from a loop that sleeps in wall time.
"""

import math
import threading
import time
from typing import Any, Callable, Optional, Sequence, Tuple

from sk_tracking.control.limits import out_of_bounds
from sk_tracking.control.mux_config import MuxInput, MuxLock
from sk_tracking.control.guards import VelocityGuard
from sk_tracking.control.safety import DEVICE_LIMITS, TIMING_LIMITS
from sk_tracking.control.watchdog import Clock, Watchdog
from sk_tracking.core.health import OK, WARN, EventRate, Status, format_age

#: A Twist as six numbers: linear x, y, z (m/s), angular x, y, z (rad/s).
ZERO = (0.0,) * 6


class _Source:
    """An input's state: its watchdog, last value and when it last became fresh."""

    def __init__(self, spec: MuxInput, clock: Clock):
        self.spec = spec
        self.watchdog = Watchdog(spec.timeout_s, clock)
        self.value: Tuple[float, ...] = ZERO
        self.fresh_since_s: Optional[float] = None
        self.rate = EventRate(clock=clock)


class _LockState:
    """A lock's state: held by message, or by a timed-out heartbeat."""

    def __init__(self, spec: MuxLock, clock: Clock):
        self.spec = spec
        self.watchdog = None if spec.timeout_s is None else Watchdog(spec.timeout_s, clock)
        self.locked = False
        self.heard = False

    def held(self, now: float) -> bool:
        if self.watchdog is not None and self.watchdog.expired(now):
            return True
        return self.locked

    def describe(self, now: float) -> str:
        if self.watchdog is not None and self.watchdog.expired(now):
            return 'held (%s)' % ('never heard' if not self.heard else 'silent for %.2f s' % (self.watchdog.age_s(now) or 0.0))
        if not self.heard:
            return 'free (never heard)'
        return 'held' if self.locked else 'free'


class CmdVelMux:
    """Chooses which of several Twist inputs drives a base (see the module docstring).

    The choice is this class's; what goes out, and when, is the safety layer's
    (:class:`sk_tracking.control.guards.VelocityGuard`, as for every mover): the base's
    hard limits (:data:`sk_tracking.control.safety.DEVICE_LIMITS`), the rate cap, the
    stop's repeated zeros, the wall-clock backstop and the last zero on shutdown.

    Args:
        publish: callable taking a Twist as a 6-tuple of floats (see :data:`ZERO`).
        inputs: sequence of :class:`MuxInput` (at least one, names unique).
        locks: sequence of :class:`MuxLock` (names unique).
        stop_repeats: zeros sent when every input has gone stale or a lock is taken
            (1-20).
        rate_hz: the highest output rate, the repeat rate while the base moves, and the
            spacing of the stop's zeros (1-100).
        clock: callable returning monotonic seconds (the wall clock).
        warn: callable taking a message, for dropped input (the node throttles it).
        on_select: callable taking the selected input's name, "" for none (every input
            stale, or the selected one held by a lock); called on each change, with the
            mux's lock held.

    Raises:
        ValueError: no input, a name given twice, a priority outside 0-255, a timeout
            that is not a finite number > 0, or stop_repeats/rate_hz beyond their bounds.
    """

    def __init__(self, publish: Callable[[Tuple[float, ...]], Any], inputs: Sequence[MuxInput],
                 locks: Sequence[MuxLock] = (), stop_repeats: int = 3, rate_hz: float = 50.0,
                 clock: Clock = time.monotonic, warn: Optional[Callable[[str], Any]] = None,
                 on_select: Optional[Callable[[str], Any]] = None):
        for name, value in (('stop_repeats', stop_repeats), ('rate_hz', rate_hz)):
            message = out_of_bounds(name, value)
            if message:
                raise ValueError(message)
        if not inputs:
            raise ValueError('the mux needs at least one input')
        names = [spec.name for spec in list(inputs) + list(locks)]
        if len(set(names)) != len(names):
            raise ValueError('input and lock names must be unique, got %s' % ', '.join(names))
        for spec in list(inputs) + list(locks):
            if isinstance(spec.priority, bool) or not isinstance(spec.priority, int) or not 0 <= spec.priority <= 255:
                raise ValueError('%s: priority must be a whole number in [0, 255], got %r' % (spec.name, spec.priority))
        self._publish = publish
        self._clock = clock
        self._warn = warn or (lambda message: None)
        self._on_select = on_select or (lambda name: None)
        self.stop_repeats = int(stop_repeats)
        self.period_s = 1.0 / rate_hz
        self._sources = {spec.name: _Source(spec, clock) for spec in inputs}
        self._locks = {spec.name: _LockState(spec, clock) for spec in locks}
        self._mutex = threading.RLock()
        self._selected = ''
        self.reason = 'no input yet'
        self.dropped = 0
        self.outputs = EventRate(clock=clock)
        # The output stage: the safety layer's guard over a base's six Twist axes. Its own
        # watchdog is the longest input timeout allowed (the inputs' own decide first);
        # its backstop counts the same wall clock.
        linear, angular = DEVICE_LIMITS['base']['linear_mps'], DEVICE_LIMITS['base']['angular_radps']
        self.guard = VelocityGuard(self._send, (linear,) * 3 + (angular,) * 3,
                                   timeout_s=TIMING_LIMITS['timeout_s'][1], rate_hz=rate_hz,
                                   stop_repeats=stop_repeats, sync_timeout_s=TIMING_LIMITS['timeout_s'][1],
                                   clock=clock, wall_clock=clock, warn=self._warn, input_name='selected input')

    def _send(self, values: Tuple[float, ...]) -> None:
        self._publish(values)
        self.outputs.tick()

    # --- input ---------------------------------------------------------------------------

    def on_input(self, name: str, values: Sequence[float], now: Optional[float] = None) -> bool:
        """Takes one Twist of input ``name`` (six numbers, see :data:`ZERO`).

        Returns:
            False when the message was dropped (a value that is not finite), else True.

        Raises:
            KeyError: ``name`` is not an input.
        """
        source = self._sources[name]
        values = tuple(values)
        if len(values) != 6 or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
            with self._mutex:
                self.dropped += 1
            self._warn('cmd_vel_mux: input %s sent a Twist with a value that is not finite: dropped' % name)
            return False
        with self._mutex:
            now = self._clock() if now is None else now
            if source.watchdog.expired(now):
                source.fresh_since_s = now
            source.watchdog.feed(now)
            source.value = tuple(float(v) for v in values)
            source.rate.tick(now)
            self._update_locked(now, arrival=name)
        return True

    def on_lock(self, name: str, locked: bool, now: Optional[float] = None) -> None:
        """Takes one message of lock ``name``: ``locked`` true holds it.

        Raises:
            KeyError: ``name`` is not a lock.
        """
        lock = self._locks[name]
        with self._mutex:
            now = self._clock() if now is None else now
            if lock.watchdog is not None:
                lock.watchdog.feed(now)
            lock.locked = bool(locked)
            lock.heard = True
            self._update_locked(now)

    def tick(self, now: Optional[float] = None) -> None:
        """Applies the timeouts, then the guard's tick (repeats, deferred changes, zeros)."""
        with self._mutex:
            now = self._clock() if now is None else now
            self._update_locked(now)
            self.guard.tick(now)

    def check_backstop(self, wall_now: Optional[float] = None) -> bool:
        """The guard's wall-clock backstop (see :class:`VelocityGuard`)."""
        return self.guard.check_backstop(wall_now)

    def seconds_to_next_tick(self, now: Optional[float] = None) -> float:
        """How long the caller may sleep before the next :meth:`tick`: at most one period,
        less when an input's or a lock's timeout or the guard's next send falls due sooner."""
        with self._mutex:
            now = self._clock() if now is None else now
            wait_s = self.guard.seconds_to_next_tick(now)
            deadlines = [s.watchdog.deadline() for s in self._sources.values() if not s.watchdog.expired(now)]
            deadlines += [lock.watchdog.deadline() for lock in self._locks.values()
                          if lock.watchdog is not None and not lock.watchdog.expired(now)]
            for deadline in (d for d in deadlines if d is not None):
                # Just past the deadline: the watchdogs expire strictly after it.
                wait_s = min(wait_s, deadline - now + 1e-4)
            return max(wait_s, 0.0)

    def shutdown(self) -> None:
        """Stops for good: one zero now, outside the rate limit; nothing after it."""
        with self._mutex:
            self.reason = 'shutdown'
            self.guard.shutdown()

    # --- the decision ----------------------------------------------------------------------

    def _decide_locked(self, now: float) -> Tuple[Optional[_Source], Optional[_LockState]]:
        """(the best fresh input or None, the lock holding it or None)."""
        fresh = [s for s in self._sources.values() if not s.watchdog.expired(now)]
        if not fresh:
            return None, None
        best = max(fresh, key=lambda s: (s.spec.priority, s.fresh_since_s))
        holding = [lock for lock in self._locks.values() if lock.held(now) and lock.spec.priority >= best.spec.priority]
        return best, (max(holding, key=lambda lock: lock.spec.priority) if holding else None)

    def _update_locked(self, now: float, arrival: Optional[str] = None) -> None:
        if self.guard.halted:
            return
        best, lock = self._decide_locked(now)
        selected = best.spec.name if best is not None and lock is None else ''
        if selected != self._selected:
            self._selected = selected
            self._on_select(selected)
        if best is None:
            if self.guard.moving:
                self.reason = 'no input for %.2f s' % min(s.spec.timeout_s for s in self._sources.values())
            self.guard.stop(self.reason, now)
        elif lock is not None:
            self.reason = 'held by lock %s (input %s)' % (lock.spec.name, best.spec.name)
            self.guard.command(ZERO, self.reason, now)
        else:
            self.reason = 'input %s' % best.spec.name
            if arrival == best.spec.name:
                self.guard.command(best.value, self.reason, now)

    # --- state, health ---------------------------------------------------------------------

    @property
    def selected(self) -> str:
        """The input whose commands go out, "" for none."""
        with self._mutex:
            return self._selected

    def status(self, now: Optional[float] = None) -> Status:
        """The mux's health (:class:`sk_tracking.core.health.Status`) for /diagnostics.

        OK while an input is selected, and while every input is silent (idle: the base
        was stopped); WARN while a lock holds the selected input at zero. The values: the
        selected input, the reason, the output rate, the Twists dropped, each input's age
        and rate, each lock's state.
        """
        with self._mutex:
            now = self._clock() if now is None else now
            selected, reason, dropped = self._selected, self.reason, self.dropped
            best, lock = self._decide_locked(now)
            values = [('selected', selected or 'none'), ('reason', reason),
                      ('output_rate_hz', '%.1f' % self.outputs.rate_hz(now)), ('dropped_non_finite', str(dropped))]
            for name, source in self._sources.items():
                values += [('%s_age_s' % name, format_age(source.watchdog.age_s(now))),
                           ('%s_rate_hz' % name, '%.1f' % source.rate.rate_hz(now)),
                           ('%s_fresh' % name, str(not source.watchdog.expired(now)).lower())]
            values += [('lock_%s' % name, state.describe(now)) for name, state in self._locks.items()]
        if lock is not None:
            return Status(WARN, 'zero: %s' % reason, values)
        if best is None:
            return Status(OK, 'idle: %s' % reason, values)
        return Status(OK, 'driving from %s' % selected, values)
