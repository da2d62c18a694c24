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
import threading
import time

# LIMITS, Watchdog, the rate constants and the parameter builder live in limits.py,
# watchdog.py and robot_control_config.py; imported here by name too, for the scripts,
# tests and modules that import them from this module.
from sk_tracking.control.limits import (LIMITS, PERIOD_TOLERANCE, SPEED_BOUNDS, SPEED_LIMIT_OF, TUNABLE,  # noqa: F401
                                        TUNABLE_LIMITS, URGENT_STOP_INTERVAL_S, bounds_of, clamp, out_of_bounds,
                                        step, tuned_values)
from sk_tracking.control.robot_control_config import (DEFAULT_CMD_VEL_TOPICS, DEFAULTS,  # noqa: F401
                                                      RobotControlConfig, check_topic_name, robot_control_config)
from sk_tracking.control.watchdog import Backstop, Watchdog  # noqa: F401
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

    def __init__(self, publish, linear_speed_mps=0.1, angular_speed_radps=0.1,
                 max_linear_mps=0.5, max_angular_radps=1.0, max_linear_accel_mps2=0.5,
                 max_angular_accel_radps2=1.0, timeout_s=0.5, rate_hz=20.0, stop_repeats=3,
                 sync_timeout_s=10.0, clock=time.monotonic, wall_clock=time.monotonic, warn=None):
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
        self.watchdog = Watchdog(timeout_s, clock)
        self.backstop = Backstop(sync_timeout_s, self.stop_repeats, self.period_s, wall_clock)
        self._wall_clock = wall_clock
        #: The configured maxima: live tuning never goes above them.
        self.ceilings = {name: getattr(self, name) for name in TUNABLE_LIMITS}
        self.gestures = EventRate(clock=wall_clock)
        self.commands = EventRate(clock=wall_clock)
        self._lock = threading.Lock()
        self._target = ZERO
        self._output = ZERO
        self._last_publish_s = None
        self._last_urgent_stop_s = None
        self._zeros_left = 0
        self._halted = False
        self.stop_reason = 'not started'

    # --- the original project's API ------------------------------------------------------

    def move_straight(self):
        """Forward at linear_speed_mps, published at once (or one period after the last)."""
        self._set_and_publish(Velocity(self.linear_speed_mps, 0.0), 'GO')

    def move_back(self):
        """Backwards at linear_speed_mps, published at once (or one period after the last)."""
        self._set_and_publish(Velocity(-self.linear_speed_mps, 0.0), 'BACK')

    def turn_left(self):
        """Counter-clockwise (positive angular z, REP 103) at angular_speed_radps."""
        self._set_and_publish(Velocity(0.0, self.angular_speed_radps), 'LEFT')

    def turn_right(self):
        """Clockwise (negative angular z) at angular_speed_radps."""
        self._set_and_publish(Velocity(0.0, -self.angular_speed_radps), 'RIGHT')

    def stop(self):
        """Zero velocity, published at once (or one period after the last command)."""
        self._set_and_publish(ZERO, 'STOP')

    def publish_once_in_cmd_vel(self, now=None):
        """Publishes the current command if one is due: call it at least at rate_hz.

        Applies the watchdog, the rate limit (nothing when the last command is less than
        a period old), the acceleration and speed limits, and the stop rules (see the
        class docstring).

        Returns:
            The command in force after the call: the Velocity just published, or the
            last one when the rate limit holds a new one back; None when the node is
            silent (stopped, its zeros sent).
        """
        with self._lock:
            now = self._clock() if now is None else now
            if self._target != ZERO and self.watchdog.expired(now):
                self._set_target_locked(ZERO, 'no gesture for %.2f s' % self.watchdog.timeout_s)
            if self._last_publish_s is not None and \
                    now - self._last_publish_s < self.period_s * (1.0 - PERIOD_TOLERANCE) and \
                    not self._urgent_stop_locked(now):
                # The rate limit: the next tick publishes whatever is current then.
                return None if self._output == ZERO and self._zeros_left <= 0 else self._output
            if self._target == ZERO:
                out = ZERO  # stopping is never ramped
            else:
                if self._last_publish_s is None:
                    dt_s = self.period_s
                else:
                    dt_s = min(max(now - self._last_publish_s, 0.0), self.period_s)
                out = Velocity(
                    step(self._output.linear_mps, self._target.linear_mps, self.max_linear_accel_mps2 * dt_s),
                    step(self._output.angular_radps, self._target.angular_radps,
                          self.max_angular_accel_radps2 * dt_s))
            # The speeds are checked against the limits at construction; the clamp keeps
            # the output inside them whatever changes the speeds later.
            out = Velocity(clamp(out.linear_mps, self.max_linear_mps),
                           clamp(out.angular_radps, self.max_angular_radps))
            if out == ZERO:
                if self._zeros_left <= 0:
                    self._output = out
                    return None
                self._zeros_left -= 1
            else:
                self._zeros_left = self.stop_repeats
            self._output = out
            self._last_publish_s = now
            self._publish(out)
            self.commands.tick()
            return out

    def _urgent_stop_locked(self, now):
        """True (and counted) when a stop may skip the rate limit now (see URGENT_STOP_INTERVAL_S)."""
        if self._target != ZERO or self._output == ZERO:
            return False
        if self._last_urgent_stop_s is not None and now - self._last_urgent_stop_s < URGENT_STOP_INTERVAL_S:
            return False
        self._last_urgent_stop_s = now
        return True

    def seconds_to_next_tick(self, now=None):
        """How long the caller may wait before the next :meth:`publish_once_in_cmd_vel`.

        That is when the next repeat, a deferred change or the watchdog's expiry is due,
        and never more than one period.
        """
        with self._lock:
            now = self._clock() if now is None else now
            wait_s = self.period_s
            if self._last_publish_s is not None:
                wait_s = min(wait_s, self._last_publish_s + self.period_s - now)
            deadline = self.watchdog.deadline()
            if self._target != ZERO and deadline is not None:
                wait_s = min(wait_s, deadline - now)
            return max(wait_s, 0.0)

    # --- gesture input ---------------------------------------------------------------------

    def apply_gesture(self, name, action, now=None):
        """Takes one Gesture message's ``name`` and ``action``; feeds the watchdog.

        A gesture that changes the command is published at once rather than at the next
        tick (when the rate limit allows), so a stop (or a start) does not wait up to one
        period (measured by make bench: change -> Twist p95 fell by about the 50 ms tick).

        Args:
            name: the recognised class, "" for nobody in view.
            action: the mapped action, "" for none.
        """
        with self._lock:
            before = self._target
            self._apply_gesture_locked(name, action, now)
            changed = self._target != before
        if changed:
            self.publish_once_in_cmd_vel(now)

    def _apply_gesture_locked(self, name, action, now):
        """apply_gesture's decision; the caller holds the lock."""
        self.watchdog.feed(now)
        self.backstop.feed()
        self.gestures.tick()
        if self._halted:
            return
        if name == '':
            self._set_target_locked(ZERO, 'nobody in view')
        elif action in MOTION_ACTIONS:
            lin, ang = MOTION_ACTIONS[action]
            self._set_target_locked(Velocity(lin * self.linear_speed_mps, ang * self.angular_speed_radps), action)
        elif action == '':
            self._set_target_locked(ZERO, 'no action for %s' % name)
        elif action in KNOWN_ACTIONS:
            self._set_target_locked(ZERO, action)
        else:
            self._warn('gesture %s has unknown action %s: stopping' % (brief(name, 60), brief(action, 60)))
            self._set_target_locked(ZERO, 'unknown action %s' % brief(action, 60))

    def shutdown(self):
        """Stops for good: the target becomes zero and one zero is published now."""
        with self._lock:
            self._halted = True
            self._target = ZERO
            self._output = ZERO
            self._zeros_left = 0
            self.stop_reason = 'shutdown'
            self._publish(ZERO)  # outside the rate limit: the last word must go out

    # --- the wall-clock backstop, live tuning, health ----------------------------------------

    @property
    def moving(self):
        """True while the command, or the last one published, is not zero."""
        with self._lock:
            return self._moving_locked()

    def _moving_locked(self):
        return self._target != ZERO or self._output != ZERO

    def check_backstop(self, wall_now=None):
        """Stops the base when no gesture came for ``sync_timeout_s`` of wall time.

        Call it from a loop on the wall clock at least once per period (the node's tick
        thread): it publishes a zero at once, outside the rate limit (which counts
        ``clock``, the one that may have stalled), then ``stop_repeats`` - 1 more one
        period apart. The next gesture drives again.

        Returns:
            True when it published a zero.
        """
        with self._lock:
            if self._halted or not self.backstop.due(self._moving_locked(), wall_now):
                return False
            if self._moving_locked():
                self.stop_reason = 'no gesture for %.1f s of wall time' % self.backstop.timeout_s
            self._target = ZERO
            self._output = ZERO
            self._zeros_left = 0
            self._publish(ZERO)
            self.commands.tick()
            return True

    def tunables(self):
        """What :meth:`tune` changes, as :class:`sk_tracking.core.tuning.Tunable` values.

        Each is in force now, with bounds 0 (exclusive: the library refuses 0) to its
        configured maximum: a limit's own start value, a speed's limit's start value.
        """
        with self._lock:
            return [Tunable(name, 'double', getattr(self, name), 0.0,
                            self.ceilings[SPEED_LIMIT_OF.get(name, name)], TUNING_DESCRIPTIONS[name])
                    for name in TUNABLE]

    def tune(self, **changes):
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
            if self._target != ZERO and not self._halted:
                # The motion in force takes the new speeds now, not at the next gesture.
                lin, ang = _sign(self._target.linear_mps), _sign(self._target.angular_radps)
                self._target = Velocity(lin * self.linear_speed_mps, ang * self.angular_speed_radps)
        for name, (wanted, applied) in sorted(clamped.items()):
            self._warn('%s %g is above its maximum: %g in force' % (name, wanted, applied))
        return values

    def status(self):
        """Robot control's health (:class:`sk_tracking.core.health.Status`) for /diagnostics.

        OK while gestures arrive; WARN when none came for ``timeout_s`` (wall clock) or
        none yet: the gesture source is silent. The message says moving, or stopped and
        why; the values give the command in force, gesture and Twist rates and the last
        gesture's age (wall clock), and the speeds and limits in force.
        """
        with self._lock:
            moving = self._moving_locked()
            reason, output = self.stop_reason, self._output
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
    def target(self):
        """The commanded Velocity before limits."""
        with self._lock:
            return self._target

    # --- internals -------------------------------------------------------------------------

    def _set_and_publish(self, velocity, reason):
        with self._lock:
            self.watchdog.feed()
            self.backstop.feed()
            if not self._halted:
                self._set_target_locked(velocity, reason)
            if velocity == ZERO:
                self._zeros_left = max(self._zeros_left, 1)  # an explicit stop() always goes out
        self.publish_once_in_cmd_vel()

    def _set_target_locked(self, velocity, reason):
        if velocity == ZERO and self._target != ZERO:
            self.stop_reason = reason
        self._target = velocity


#: One line per live-tunable setting, for rqt_reconfigure.
TUNING_DESCRIPTIONS = {
    'linear_speed_mps': 'GO/BACK speed, m/s (at most max_linear_mps)',
    'angular_speed_radps': 'LEFT/RIGHT turn rate, rad/s (at most max_angular_radps)',
    'max_linear_mps': 'limit on |linear.x| of every Twist, m/s (at most the configured maximum)',
    'max_angular_radps': 'limit on |angular.z| of every Twist, rad/s (at most the configured maximum)',
    'max_linear_accel_mps2': 'ramp limit when speeding up, m/s^2 (at most the configured value)',
    'max_angular_accel_radps2': 'ramp limit when turning faster, rad/s^2 (at most the configured value)',
}


def _sign(value):
    return (value > 0) - (value < 0)
