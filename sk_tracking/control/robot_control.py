"""Mobile-base control from gesture actions, with the safety rules, without rospy.

:class:`RobotControl` keeps the original project's API (``move_straight``,
``move_back``, ``turn_left``, ``turn_right``, ``stop``, ``publish_once_in_cmd_vel``) and
adds what it lacked: a watchdog that stops the base when gestures stop arriving, speed
and acceleration limits, and REP 103 signs (``turn_left`` gives positive angular z, a
counter-clockwise turn seen from above; the original published -0.1 there, which turns
a REP 103 robot right).

The class does not know about ROS: it hands :class:`Velocity` values to an injected
``publish`` callable, and the node turns them into geometry_msgs/Twist on every topic.

Every safety-relevant setting has a hard bound in :data:`LIMITS` that no configuration
can exceed (issue #17: ``timeout_s: .inf`` switched the watchdog off).
"""

import collections
import time
from typing import Any, Callable, Dict, List, Optional, Sequence

# The bounds and tuning rules live in limits.py, the watchdog in watchdog.py, the
# parameters' declaration (with the tunables' docs) in robot_control_config.py.
from sk_tracking.control.limits import SPEED_LIMIT_OF, TUNABLE, TUNABLE_LIMITS, out_of_bounds, tuned_values
from sk_tracking.control.guards import VelocityGuard
from sk_tracking.control.watchdog import Clock
from sk_tracking.control.robot_control_config import ROBOT_CONTROL_PARAMETERS
from sk_tracking.core.actions import KNOWN_ACTIONS
from sk_tracking.core.config_files import brief
from sk_tracking.core.health import OK, WARN, EventRate, Status, format_age
from sk_tracking.core.tuning import Tunable

#: A base command: forward speed in m/s (negative backwards) and yaw rate in rad/s
#: (positive counter-clockwise, REP 103).
Velocity = collections.namedtuple('Velocity', ['linear_mps', 'angular_radps'])
ZERO = Velocity(0.0, 0.0)

#: The actions that move the base: (sign of linear speed, sign of angular speed).
MOTION_ACTIONS = {'GO': (1, 0), 'BACK': (-1, 0), 'LEFT': (0, 1), 'RIGHT': (0, -1)}


class RobotControl:
    """Turns actions into base velocities, published at most ``rate_hz`` times a second.

    The caller calls :meth:`apply_gesture` for every Gesture message, and
    :meth:`publish_once_in_cmd_vel` whenever :meth:`seconds_to_next_tick` says (at least
    ``rate_hz`` times a second). While the base moves the current command is repeated
    once per period. A command that changes goes out at once when the last one is at
    least a period old, else as soon as it is: never more than ``rate_hz`` commands per
    second, however fast gestures arrive (issue #17: alternating gestures at 1 kHz gave
    1,000 Twists/s). The one exception is a stop while moving: it goes out at once, but
    only once per :data:`URGENT_STOP_INTERVAL_S` (so at most ``rate_hz`` + 1 a second). The command becomes zero, without deceleration ramp, when no
    gesture arrived for ``timeout_s``, when the gesture name is "" (nobody in view), when
    the action is "" (unmapped or low confidence), STOP or any action that is not a base
    motion, and after :meth:`shutdown`. A zero is published ``stop_repeats`` times after
    motion ends, then the node stays silent so another source may use the topic; it
    never publishes before the first motion.

    The watchdog counts ``clock``; in video time that is ROS time, which stands still when
    /clock stalls. A backstop on ``wall_clock`` (:class:`Backstop`) stops the base when no
    gesture arrived for ``sync_timeout_s`` of wall time, whatever /clock does: the caller
    calls :meth:`check_backstop` from a loop that runs on the wall clock.

    Speeds and limits may change while it runs (:meth:`tune`), never above the values it
    was built with (the configured maxima).

    Args:
        publish: callable taking a :class:`Velocity`.
        linear_speed_mps: speed of GO and BACK (the original project: 0.1, or 0.05).
        angular_speed_radps: yaw rate of LEFT and RIGHT (the original: 0.1).
        max_linear_mps: limit on |linear| of every published command.
        max_angular_radps: limit on |angular| of every published command.
        max_linear_accel_mps2: limit on the change of linear speed per second.
        max_angular_accel_radps2: limit on the change of yaw rate per second.
        timeout_s: silence after which the base stops (default 0.5 s).
        rate_hz: the highest publishing rate, and the rate of the repeats.
        stop_repeats: how many zero commands follow the end of a motion.
        sync_timeout_s: wall-clock silence after which the backstop stops the base.
        clock: callable returning monotonic seconds (ROS time in video time).
        wall_clock: callable returning wall-clock monotonic seconds, for the backstop
            and the rates and ages of :meth:`status`.
        warn: callable taking a message, for dropped input (the node passes a throttled
            logger).

    Every setting must lie within its bound in :data:`LIMITS`.

    Raises:
        ValueError: a setting is not a finite number within its bound, or a speed
            exceeds its limit.
    """

    def __init__(self, publish: Callable[[Velocity], Any], linear_speed_mps: float = 0.1,
                 angular_speed_radps: float = 0.1, max_linear_mps: float = 0.5, max_angular_radps: float = 1.0,
                 max_linear_accel_mps2: float = 0.5, max_angular_accel_radps2: float = 1.0, timeout_s: float = 0.5,
                 rate_hz: float = 20.0, stop_repeats: int = 3, sync_timeout_s: float = 10.0,
                 clock: Clock = time.monotonic, wall_clock: Clock = time.monotonic,
                 warn: Optional[Callable[[str], Any]] = None):
        settings = {'linear_speed_mps': linear_speed_mps, 'angular_speed_radps': angular_speed_radps,
                    'max_linear_mps': max_linear_mps, 'max_angular_radps': max_angular_radps,
                    'max_linear_accel_mps2': max_linear_accel_mps2,
                    'max_angular_accel_radps2': max_angular_accel_radps2, 'timeout_s': timeout_s,
                    'rate_hz': rate_hz, 'stop_repeats': stop_repeats, 'sync_timeout_s': sync_timeout_s}
        for name, value in settings.items():
            message = out_of_bounds(name, value)
            if message:
                raise ValueError(message)
        if linear_speed_mps > max_linear_mps:
            raise ValueError('linear_speed_mps %g exceeds max_linear_mps %g' % (linear_speed_mps, max_linear_mps))
        if angular_speed_radps > max_angular_radps:
            raise ValueError('angular_speed_radps %g exceeds max_angular_radps %g'
                             % (angular_speed_radps, max_angular_radps))
        self._publish = publish
        self.linear_speed_mps = float(linear_speed_mps)
        self.angular_speed_radps = float(angular_speed_radps)
        self.max_linear_mps = float(max_linear_mps)
        self.max_angular_radps = float(max_angular_radps)
        self.max_linear_accel_mps2 = float(max_linear_accel_mps2)
        self.max_angular_accel_radps2 = float(max_angular_accel_radps2)
        self.period_s = 1.0 / rate_hz
        self.stop_repeats = int(stop_repeats)
        self._clock = clock
        self._warn = warn or (lambda message: None)
        self.gestures = EventRate(clock=wall_clock)
        self.commands = EventRate(clock=wall_clock)
        # The one safety layer (control/safety.py): watchdog, rate cap, limits, ramps,
        # stop repeats and the wall-clock backstop are the guard's; this class maps
        # actions to velocities and keeps the original project's API on top.
        self.guard = VelocityGuard(self._send, (self.max_linear_mps, self.max_angular_radps), timeout_s=timeout_s,
                                   rate_hz=rate_hz, stop_repeats=stop_repeats, sync_timeout_s=sync_timeout_s,
                                   accel_limits=(self.max_linear_accel_mps2, self.max_angular_accel_radps2),
                                   clock=clock, wall_clock=wall_clock, warn=self._warn, input_name='gesture')
        self.watchdog = self.guard.watchdog
        self.backstop = self.guard.backstop
        self._wall_clock = wall_clock
        #: The configured maxima: live tuning never goes above them.
        self.ceilings = {name: getattr(self, name) for name in TUNABLE_LIMITS}
        self._lock = self.guard.lock

    def _send(self, values: Sequence[float]) -> None:
        self._publish(Velocity(*values))
        self.commands.tick()

    @property
    def stop_reason(self) -> str:
        """Why the base stopped last ('not started' before the first motion)."""
        return self.guard.stop_reason

    # --- the original project's API ------------------------------------------------------

    def move_straight(self) -> None:
        """Forward at linear_speed_mps, published at once (or one period after the last)."""
        self._set_and_publish(Velocity(self.linear_speed_mps, 0.0), 'GO')

    def move_back(self) -> None:
        """Backwards at linear_speed_mps, published at once (or one period after the last)."""
        self._set_and_publish(Velocity(-self.linear_speed_mps, 0.0), 'BACK')

    def turn_left(self) -> None:
        """Counter-clockwise (positive angular z, REP 103) at angular_speed_radps."""
        self._set_and_publish(Velocity(0.0, self.angular_speed_radps), 'LEFT')

    def turn_right(self) -> None:
        """Clockwise (negative angular z) at angular_speed_radps."""
        self._set_and_publish(Velocity(0.0, -self.angular_speed_radps), 'RIGHT')

    def stop(self) -> None:
        """Zero velocity, published at once (or one period after the last command)."""
        self._set_and_publish(ZERO, 'STOP')

    def publish_once_in_cmd_vel(self, now: Optional[float] = None) -> Optional[Velocity]:
        """Publishes the current command if one is due: call it at least at rate_hz.

        Applies the watchdog, the rate limit (nothing when the last command is less than
        a period old), the acceleration and speed limits, and the stop rules (see the
        class docstring).

        Returns:
            The command in force after the call: the Velocity just published, or the
            last one when the rate limit holds a new one back; None when the node is
            silent (stopped, its zeros sent).
        """
        out = self.guard.tick(now)
        return None if out is None else Velocity(*out)

    def seconds_to_next_tick(self, now: Optional[float] = None) -> float:
        """How long the caller may wait before the next :meth:`publish_once_in_cmd_vel`.

        That is when the next repeat, a deferred change or the watchdog's expiry is due,
        and never more than one period.
        """
        return self.guard.seconds_to_next_tick(now)

    # --- gesture input ---------------------------------------------------------------------

    def apply_gesture(self, name: str, action: str, now: Optional[float] = None) -> None:
        """Takes one Gesture message's ``name`` and ``action``; feeds the watchdog.

        A gesture that changes the command is published at once rather than at the next
        tick (when the rate limit allows), so a stop (or a start) does not wait up to one
        period (measured by make bench: change -> Twist p95 fell by about the 50 ms tick).

        Args:
            name: the recognised class, "" for nobody in view.
            action: the mapped action, "" for none.
        """
        with self._lock:
            changed = self._apply_gesture_locked(name, action, now)
        if changed:
            self.publish_once_in_cmd_vel(now)

    def _apply_gesture_locked(self, name: str, action: str, now: Optional[float]) -> bool:
        """apply_gesture's decision; the caller holds the lock. True when the target changed."""
        self.guard.feed(now)
        self.gestures.tick()
        if name == '':
            return self.guard.set_target(ZERO, 'nobody in view')
        if action in MOTION_ACTIONS:
            lin, ang = MOTION_ACTIONS[action]
            return self.guard.set_target(Velocity(lin * self.linear_speed_mps, ang * self.angular_speed_radps), action)
        if action == '':
            return self.guard.set_target(ZERO, 'no action for %s' % name)
        if action in KNOWN_ACTIONS:
            return self.guard.set_target(ZERO, action)
        self._warn('gesture %s has unknown action %s: stopping' % (brief(name, 60), brief(action, 60)))
        return self.guard.set_target(ZERO, 'unknown action %s' % brief(action, 60))

    def shutdown(self) -> None:
        """Stops for good: the target becomes zero and one zero is published now."""
        self.guard.shutdown()

    # --- the wall-clock backstop, live tuning, health ----------------------------------------

    @property
    def moving(self) -> bool:
        """True while the command, or the last one published, is not zero."""
        return self.guard.moving

    def check_backstop(self, wall_now: Optional[float] = None) -> bool:
        """Stops the base when no gesture came for ``sync_timeout_s`` of wall time.

        Call it from a loop on the wall clock at least once per period (the node's tick
        thread): it publishes a zero at once, outside the rate limit (which counts
        ``clock``, the one that may have stalled), then ``stop_repeats`` - 1 more one
        period apart. The next gesture drives again.

        Returns:
            True when it published a zero.
        """
        return self.guard.check_backstop(wall_now)

    def tunables(self) -> List[Tunable]:
        """What :meth:`tune` changes, as :class:`sk_tracking.core.tuning.Tunable` values.

        Each is in force now, with bounds 0 (exclusive: the library refuses 0) to its
        configured maximum: a limit's own start value, a speed's limit's start value.
        """
        with self._lock:
            return ROBOT_CONTROL_PARAMETERS.tunables(
                {name: getattr(self, name) for name in TUNABLE},
                maximum={name: self.ceilings[SPEED_LIMIT_OF.get(name, name)] for name in TUNABLE})

    def tune(self, **changes: Any) -> Dict[str, float]:
        """Changes speeds and limits while it runs (the names of :data:`TUNABLE`).

        A limit above its configured maximum (:attr:`ceilings`: the value robot control
        was built with) is clamped to it; a speed above its limit in force is clamped to
        that limit; a limit lowered below a speed lowers the speed with it. Each clamp is
        reported through ``warn``. The command in force follows at once: a lower limit
        caps the next Twist, a new speed is reached through the acceleration ramp.

        Args:
            changes: name -> value (m/s, rad/s, m/s^2, rad/s^2).

        Returns:
            dict: every tunable setting -> the value in force after the call.

        Raises:
            sk_tracking.core.tuning.TuningError: an unknown name, or a value that is not
                a finite number > 0 (NaN, inf, a string, 0): nothing is changed.
        """
        with self._lock:
            values, clamped = tuned_values({name: getattr(self, name) for name in TUNABLE}, self.ceilings, changes)
            for name, value in values.items():
                setattr(self, name, value)
            self.guard.limits = [self.max_linear_mps, self.max_angular_radps]
            self.guard.accel_limits = [self.max_linear_accel_mps2, self.max_angular_accel_radps2]
            target = self.guard.target
            if target != ZERO:
                # The motion in force takes the new speeds now, not at the next gesture.
                lin, ang = _sign(target[0]), _sign(target[1])
                self.guard.set_target(Velocity(lin * self.linear_speed_mps, ang * self.angular_speed_radps))
        for name, (wanted, applied) in sorted(clamped.items()):
            self._warn('%s %g is above its maximum: %g in force' % (name, wanted, applied))
        return values

    def status(self) -> Status:
        """Robot control's health (:class:`sk_tracking.core.health.Status`) for /diagnostics.

        OK while gestures arrive; WARN when none came for ``timeout_s`` (wall clock) or
        none yet: the gesture source is silent. The message says moving, or stopped and
        why; the values give the command in force, gesture and Twist rates and the last
        gesture's age (wall clock), and the speeds and limits in force.
        """
        with self._lock:
            moving = self.guard.moving
            reason, output = self.stop_reason, Velocity(*self.guard.output)
            tuned = [(name, '%g' % getattr(self, name)) for name in TUNABLE]
        age_s = self.gestures.age_s()
        message = 'moving' if moving else 'stopped (%s)' % reason
        level = OK
        if age_s is None or age_s > self.watchdog.timeout_s:
            level = WARN
            message += '; no gesture yet' if age_s is None else '; no gesture for %.1f s' % age_s
        values = [('state', 'moving' if moving else 'stopped'), ('stop_reason', '' if moving else reason),
                  ('linear_mps', '%g' % output.linear_mps), ('angular_radps', '%g' % output.angular_radps),
                  ('gesture_rate_hz', '%.1f' % self.gestures.rate_hz()), ('last_gesture_age_s', format_age(age_s)),
                  ('twist_rate_hz', '%.1f' % self.commands.rate_hz()), ('timeout_s', '%g' % self.watchdog.timeout_s),
                  ('sync_timeout_s', '%g' % self.backstop.timeout_s)] + tuned
        return Status(level, message, values)

    @property
    def target(self) -> Velocity:
        """The commanded Velocity before limits."""
        return Velocity(*self.guard.target)

    # --- internals -------------------------------------------------------------------------

    def _set_and_publish(self, velocity: Velocity, reason: str) -> None:
        with self._lock:
            self.guard.feed()
            self.guard.set_target(velocity, reason)
            if velocity == ZERO:
                self.guard.ensure_stop_sent()  # an explicit stop() always goes out
        self.publish_once_in_cmd_vel()


def _sign(value: float) -> int:
    return (value > 0) - (value < 0)
