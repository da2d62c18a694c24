"""Mobile-base control from gesture actions, with the safety rules, without rospy.

:class:`RobotControl` keeps the original project's API (``move_straight``,
``move_back``, ``turn_left``, ``turn_right``, ``stop``, ``publish_once_in_cmd_vel``) and
adds what it lacked: a watchdog that stops the base when gestures stop arriving, speed
and acceleration limits, and REP 103 signs (``turn_left`` gives positive angular z, a
counter-clockwise turn seen from above; the original published -0.1 there, which turns
a REP 103 robot right).

The class does not know about ROS: it hands :class:`Velocity` values to an injected
``publish`` callable, and the node turns them into geometry_msgs/Twist on every topic.
"""

import collections
import math
import threading
import time

from sk_tracking.actions import KNOWN_ACTIONS
from sk_tracking.params import ParameterError, Params, parse_float

#: A base command: forward speed in m/s (negative backwards) and yaw rate in rad/s
#: (positive counter-clockwise, REP 103).
Velocity = collections.namedtuple('Velocity', ['linear_mps', 'angular_radps'])
ZERO = Velocity(0.0, 0.0)

#: The actions that move the base: (sign of linear speed, sign of angular speed).
MOTION_ACTIONS = {'GO': (1, 0), 'BACK': (-1, 0), 'LEFT': (0, 1), 'RIGHT': (0, -1)}


class Watchdog:
    """Says whether the last sign of life is older than a timeout.

    Args:
        timeout_s: how long silence is tolerated, > 0.
        clock: callable returning seconds (monotonic).
    """

    def __init__(self, timeout_s, clock=time.monotonic):
        if not timeout_s > 0:
            raise ValueError('timeout_s must be > 0, got %r' % (timeout_s,))
        self.timeout_s = timeout_s
        self._clock = clock
        self._last = None

    def feed(self, now=None):
        """Records a sign of life at ``now`` (default: the clock)."""
        self._last = self._clock() if now is None else now

    def expired(self, now=None):
        """True when never fed, or fed more than ``timeout_s`` ago."""
        if self._last is None:
            return True
        now = self._clock() if now is None else now
        return now - self._last > self.timeout_s


class RobotControl:
    """Turns actions into base velocities, published at the caller's steady rate.

    The caller calls :meth:`apply_gesture` for every Gesture message and
    :meth:`publish_once_in_cmd_vel` at ``rate_hz``. Each call publishes the current
    command while the base moves. The command becomes zero, at once and without
    deceleration ramp, when no gesture arrived for ``timeout_s``, when the gesture name
    is "" (nobody in view), when the action is "" (unmapped or low confidence), STOP or
    any action that is not a base motion, and after :meth:`shutdown`. A zero is
    published ``stop_repeats`` times after motion ends, then the node stays silent so
    another source may use the topic; it never publishes before the first motion.

    Args:
        publish: callable taking a :class:`Velocity`.
        linear_speed_mps: speed of GO and BACK (the original project: 0.1, or 0.05).
        angular_speed_radps: yaw rate of LEFT and RIGHT (the original: 0.1).
        max_linear_mps: limit on |linear| of every published command.
        max_angular_radps: limit on |angular| of every published command.
        max_linear_accel_mps2: limit on the change of linear speed per second.
        max_angular_accel_radps2: limit on the change of yaw rate per second.
        timeout_s: silence after which the base stops (default 0.5 s).
        rate_hz: the rate at which the caller calls publish_once_in_cmd_vel; bounds the
            time step of the acceleration limit.
        stop_repeats: how many zero commands follow the end of a motion (>= 1).
        clock: callable returning monotonic seconds.
        warn: callable taking a message, for dropped or clamped input (the node passes
            a throttled logger).

    Raises:
        ValueError: a speed, limit or rate is not positive, or a speed exceeds its limit.
    """

    def __init__(self, publish, linear_speed_mps=0.1, angular_speed_radps=0.1,
                 max_linear_mps=0.5, max_angular_radps=1.0, max_linear_accel_mps2=0.5,
                 max_angular_accel_radps2=1.0, timeout_s=0.5, rate_hz=20.0, stop_repeats=3,
                 clock=time.monotonic, warn=None):
        for name, value in (('linear_speed_mps', linear_speed_mps),
                            ('angular_speed_radps', angular_speed_radps),
                            ('max_linear_mps', max_linear_mps),
                            ('max_angular_radps', max_angular_radps),
                            ('max_linear_accel_mps2', max_linear_accel_mps2),
                            ('max_angular_accel_radps2', max_angular_accel_radps2),
                            ('rate_hz', rate_hz)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError('%s must be a positive number, got %r' % (name, value))
        if linear_speed_mps > max_linear_mps:
            raise ValueError('linear_speed_mps %g exceeds max_linear_mps %g' % (linear_speed_mps, max_linear_mps))
        if angular_speed_radps > max_angular_radps:
            raise ValueError('angular_speed_radps %g exceeds max_angular_radps %g'
                             % (angular_speed_radps, max_angular_radps))
        if int(stop_repeats) < 1:
            raise ValueError('stop_repeats must be >= 1, got %r' % (stop_repeats,))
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
        self._lock = threading.Lock()
        self._target = ZERO
        self._output = ZERO
        self._last_tick_s = None
        self._zeros_left = 0
        self._halted = False
        self.stop_reason = 'not started'

    # --- the original project's API ------------------------------------------------------

    def move_straight(self):
        """Forward at linear_speed_mps, published at once."""
        self._set_and_publish(Velocity(self.linear_speed_mps, 0.0), 'GO')

    def move_back(self):
        """Backwards at linear_speed_mps, published at once."""
        self._set_and_publish(Velocity(-self.linear_speed_mps, 0.0), 'BACK')

    def turn_left(self):
        """Counter-clockwise (positive angular z, REP 103) at angular_speed_radps."""
        self._set_and_publish(Velocity(0.0, self.angular_speed_radps), 'LEFT')

    def turn_right(self):
        """Clockwise (negative angular z) at angular_speed_radps."""
        self._set_and_publish(Velocity(0.0, -self.angular_speed_radps), 'RIGHT')

    def stop(self):
        """Zero velocity, published at once."""
        self._set_and_publish(ZERO, 'STOP')

    def publish_once_in_cmd_vel(self, now=None):
        """Publishes the current command once: call it at rate_hz.

        Applies the watchdog, the acceleration and speed limits, and the stop rules (see
        the class docstring).

        Returns:
            The Velocity published, or None when the node stays silent.
        """
        with self._lock:
            now = self._clock() if now is None else now
            if self._target != ZERO and self.watchdog.expired(now):
                self._set_target_locked(ZERO, 'no gesture for %.2f s' % self.watchdog.timeout_s)
            if self._target == ZERO:
                out = ZERO  # stopping is never ramped
            else:
                if self._last_tick_s is None:
                    dt_s = self.period_s
                else:
                    dt_s = min(max(now - self._last_tick_s, 0.0), self.period_s)
                out = Velocity(
                    _step(self._output.linear_mps, self._target.linear_mps, self.max_linear_accel_mps2 * dt_s),
                    _step(self._output.angular_radps, self._target.angular_radps,
                          self.max_angular_accel_radps2 * dt_s))
            out = Velocity(_clamp(out.linear_mps, self.max_linear_mps),
                           _clamp(out.angular_radps, self.max_angular_radps))
            self._last_tick_s = now
            self._output = out
            if out == ZERO:
                if self._zeros_left <= 0:
                    return None
                self._zeros_left -= 1
            else:
                self._zeros_left = self.stop_repeats
            self._publish(out)
            return out

    # --- gesture input ---------------------------------------------------------------------

    def apply_gesture(self, name, action, now=None):
        """Takes one Gesture message's ``name`` and ``action``; feeds the watchdog.

        A gesture that changes the command is published at once rather than at the next
        tick, so a stop (or a start) does not wait up to one period (measured by make
        bench: change -> Twist p95 fell by about the 50 ms tick).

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
            self._warn('gesture %r has unknown action %r: stopping' % (name, action))
            self._set_target_locked(ZERO, 'unknown action %s' % action)

    def command(self, linear_mps, angular_radps, now=None):
        """Sets an arbitrary velocity (for callers beyond the five actions); feeds the watchdog.

        A value that is not a finite number is replaced by zero, a value beyond its
        limit is clamped to it; both are reported through ``warn``.
        """
        values = []
        for name, value, limit in (('linear', linear_mps, self.max_linear_mps),
                                   ('angular', angular_radps, self.max_angular_radps)):
            try:
                value = float(value)
            except (TypeError, ValueError):
                value = float('nan')
            if not math.isfinite(value):
                self._warn('%s velocity %r is not a finite number: using 0' % (name, value))
                value = 0.0
            elif abs(value) > limit:
                self._warn('%s velocity %g beyond limit %g: clamped' % (name, value, limit))
                value = _clamp(value, limit)
            values.append(value)
        with self._lock:
            self.watchdog.feed(now)
            if not self._halted:
                self._set_target_locked(Velocity(*values), 'command')

    def shutdown(self):
        """Stops for good: the target becomes zero and one zero is published now."""
        with self._lock:
            self._halted = True
            self._target = ZERO
            self._output = ZERO
            self._zeros_left = 0
            self.stop_reason = 'shutdown'
            self._publish(ZERO)

    @property
    def target(self):
        """The commanded Velocity before limits."""
        with self._lock:
            return self._target

    # --- internals -------------------------------------------------------------------------

    def _set_and_publish(self, velocity, reason):
        with self._lock:
            self.watchdog.feed()
            if not self._halted:
                self._set_target_locked(velocity, reason)
            if velocity == ZERO:
                self._zeros_left = max(self._zeros_left, 1)  # an explicit stop() always goes out
        self.publish_once_in_cmd_vel()

    def _set_target_locked(self, velocity, reason):
        if velocity == ZERO and self._target != ZERO:
            self.stop_reason = reason
        self._target = velocity


def _step(current, target, max_delta):
    delta = target - current
    if delta > max_delta:
        return current + max_delta
    if delta < -max_delta:
        return current - max_delta
    return target


def _clamp(value, limit):
    return max(-limit, min(limit, value))


RobotControlConfig = collections.namedtuple('RobotControlConfig', [
    'cmd_vel_topics', 'linear_speed_mps', 'angular_speed_radps', 'max_linear_mps',
    'max_angular_radps', 'max_linear_accel_mps2', 'max_angular_accel_radps2', 'timeout_s',
    'rate_hz', 'stop_repeats'])

DEFAULT_CMD_VEL_TOPICS = ('cmd_vel', '/summit_xl_control/cmd_vel')


def robot_control_config(lookup):
    """Reads and validates the robot control node's parameters.

    Args:
        lookup: callable name -> value or MISSING.

    Raises:
        ParameterError: naming the first bad parameter.
    """
    get = Params(lookup).raw

    topics = get('cmd_vel_topics', list(DEFAULT_CMD_VEL_TOPICS))
    if isinstance(topics, str):
        topics = [t.strip() for t in topics.split(',')]
    if not isinstance(topics, (list, tuple)) or not topics or \
            not all(isinstance(t, str) and t.strip() for t in topics):
        raise ParameterError('parameter cmd_vel_topics must be a non-empty list of topic names, got %r'
                             % (topics,))
    values = {}
    for name, default, minimum in (('linear_speed_mps', 0.1, 0.0), ('angular_speed_radps', 0.1, 0.0),
                                   ('max_linear_mps', 0.5, 0.0), ('max_angular_radps', 1.0, 0.0),
                                   ('max_linear_accel_mps2', 0.5, 0.0),
                                   ('max_angular_accel_radps2', 1.0, 0.0),
                                   ('timeout_s', 0.5, 0.01), ('rate_hz', 20.0, 0.1)):
        values[name] = parse_float(get(name, default), name, minimum=minimum)
        if values[name] <= 0:
            raise ParameterError('parameter %s must be > 0, got %g' % (name, values[name]))
    if values['linear_speed_mps'] > values['max_linear_mps']:
        raise ParameterError('parameter linear_speed_mps (%g) exceeds max_linear_mps (%g)'
                             % (values['linear_speed_mps'], values['max_linear_mps']))
    if values['angular_speed_radps'] > values['max_angular_radps']:
        raise ParameterError('parameter angular_speed_radps (%g) exceeds max_angular_radps (%g)'
                             % (values['angular_speed_radps'], values['max_angular_radps']))
    stop_repeats = parse_float(get('stop_repeats', 3), 'stop_repeats', minimum=1)
    if stop_repeats != int(stop_repeats):
        raise ParameterError('parameter stop_repeats must be a whole number, got %g' % stop_repeats)
    return RobotControlConfig(cmd_vel_topics=tuple(t.strip() for t in topics),
                              stop_repeats=int(stop_repeats), **values)
