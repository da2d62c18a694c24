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
import math
import re
import threading
import time

from sk_tracking.core.actions import KNOWN_ACTIONS
from sk_tracking.core.config_files import brief
from sk_tracking.core.params import ParameterError, Params

#: Hard bounds (lowest, highest) of the settings, checked by the constructor and by
#: :func:`robot_control_config`. A lowest bound of 0 is exclusive (the value must be > 0).
LIMITS = {
    # The longest a base may drive on after the last gesture. The design default is
    # 0.5 s (the report's detector runs at camera rate, a frame every 33-100 ms); 2 s is
    # already 20 frames at the slowest camera, and 6 m driven blind at the top speed below.
    'timeout_s': (0.0, 2.0),
    # Publishing rate. Below 1 Hz the repeats that keep a base driver's own command
    # timeout fed are gone; base controllers run at 50-100 Hz, so more than 100 Twists/s
    # only loads every cmd_vel topic.
    'rate_hz': (1.0, 100.0),
    # Speed limits: the Summit XL of the report tops out at 3 m/s; no base here turns
    # faster than about 4 rad/s (the Husky: 2).
    'max_linear_mps': (0.0, 3.0),
    'max_angular_radps': (0.0, 4.0),
    # Ramp limits: beyond these (about half a g) the ramp no longer limits anything a
    # base can do, so a larger value is a way to switch it off.
    'max_linear_accel_mps2': (0.0, 5.0),
    'max_angular_accel_radps2': (0.0, 20.0),
    # Zeros sent after a stop: 20 is a second at 20 Hz; more keeps the topic busy long
    # after the stop, so a mux never hands it to another source.
    'stop_repeats': (1, 20),
}

#: Spacing tolerance of the rate limit, as a fraction of one period: absorbs the float
#: error of clock arithmetic without letting the rate exceed rate_hz by more than 1 %.
PERIOD_TOLERANCE = 0.01

#: A stop (moving -> zero) skips the rate limit, so it never waits for the period, but
#: at most once per this interval: a flood of alternating gestures still gets no more
#: than rate_hz + 1 Twists a second.
URGENT_STOP_INTERVAL_S = 1.0

#: A base command: forward speed in m/s (negative backwards) and yaw rate in rad/s
#: (positive counter-clockwise, REP 103).
Velocity = collections.namedtuple('Velocity', ['linear_mps', 'angular_radps'])
ZERO = Velocity(0.0, 0.0)

#: The actions that move the base: (sign of linear speed, sign of angular speed).
MOTION_ACTIONS = {'GO': (1, 0), 'BACK': (-1, 0), 'LEFT': (0, 1), 'RIGHT': (0, -1)}


class Watchdog:
    """Says whether the last sign of life is older than a timeout.

    Args:
        timeout_s: how long silence is tolerated, a finite number > 0 (an infinite
            timeout would never expire: a watchdog that is switched off).
        clock: callable returning seconds (monotonic).

    Raises:
        ValueError: ``timeout_s`` is not a finite number > 0.
    """

    def __init__(self, timeout_s, clock=time.monotonic):
        if isinstance(timeout_s, bool) or not isinstance(timeout_s, (int, float)) \
                or not (math.isfinite(timeout_s) and timeout_s > 0):
            raise ValueError('timeout_s must be a finite number > 0, got %s' % brief(timeout_s))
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

    def deadline(self):
        """The clock time after which it is expired (None when never fed)."""
        return None if self._last is None else self._last + self.timeout_s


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
        clock: callable returning monotonic seconds.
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
                 clock=time.monotonic, warn=None):
        settings = {'linear_speed_mps': linear_speed_mps, 'angular_speed_radps': angular_speed_radps,
                    'max_linear_mps': max_linear_mps, 'max_angular_radps': max_angular_radps,
                    'max_linear_accel_mps2': max_linear_accel_mps2,
                    'max_angular_accel_radps2': max_angular_accel_radps2, 'timeout_s': timeout_s,
                    'rate_hz': rate_hz, 'stop_repeats': stop_repeats}
        for name, value in settings.items():
            message = _out_of_bounds(name, value)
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
                    _step(self._output.linear_mps, self._target.linear_mps, self.max_linear_accel_mps2 * dt_s),
                    _step(self._output.angular_radps, self._target.angular_radps,
                          self.max_angular_accel_radps2 * dt_s))
            # The speeds are checked against the limits at construction; the clamp keeps
            # the output inside them whatever changes the speeds later.
            out = Velocity(_clamp(out.linear_mps, self.max_linear_mps),
                           _clamp(out.angular_radps, self.max_angular_radps))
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


#: GO/BACK and LEFT/RIGHT speeds are bounded like the limits they must not exceed.
_SPEED_BOUNDS = {'linear_speed_mps': LIMITS['max_linear_mps'], 'angular_speed_radps': LIMITS['max_angular_radps']}


def _out_of_bounds(name, value):
    """Why ``value`` is not a valid ``name`` (see :data:`LIMITS`), or None when it is."""
    low, high = _SPEED_BOUNDS.get(name) or LIMITS[name]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        return '%s must be a finite number, got %s' % (name, brief(value))
    if name == 'stop_repeats' and value != int(value):
        return 'stop_repeats must be a whole number, got %s' % brief(value)
    if value > high or (value <= low if low == 0 else value < low):
        return '%s must be in %s%g, %g], got %g' % (name, '(' if low == 0 else '[', low, high, value)
    return None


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


#: A legal ROS graph name (as rosgraph.names.is_legal_name, without a trailing "/").
_TOPIC_NAME = re.compile(r'^[~/A-Za-z][A-Za-z0-9_/]*$')

#: Parameter defaults (the Summit XL of the report; see config/robots/summit_xl.yaml).
DEFAULTS = {'linear_speed_mps': 0.1, 'angular_speed_radps': 0.1, 'max_linear_mps': 0.5,
            'max_angular_radps': 1.0, 'max_linear_accel_mps2': 0.5, 'max_angular_accel_radps2': 1.0,
            'timeout_s': 0.5, 'rate_hz': 20.0, 'stop_repeats': 3}


def check_topic_name(name):
    """Why ``name`` is not a legal ROS topic name, or None when it is."""
    if not isinstance(name, str):
        return 'a topic name must be a string, got %s' % brief(name)
    if not _TOPIC_NAME.match(name) or '//' in name or name.endswith('/') or name.startswith('/~'):
        return ('%s is not a legal ROS topic name (a letter, "/" or "~" first, then letters, digits, '
                '"_" and single "/")' % brief(name))
    return None


def robot_control_config(lookup, resolve_name=None):
    """Reads and validates the robot control node's parameters, bounds included.

    Args:
        lookup: callable name -> value or MISSING.
        resolve_name: optional callable topic -> fully resolved name (the node passes
            rospy.resolve_name), so that two spellings of one topic count as one.

    Raises:
        ParameterError: naming the first bad parameter; a value beyond its bound in
            :data:`LIMITS` is one.
    """
    params = Params(lookup)
    topics = params.raw('cmd_vel_topics', list(DEFAULT_CMD_VEL_TOPICS))
    if isinstance(topics, str):
        topics = [t.strip() for t in topics.split(',')]
    if not isinstance(topics, (list, tuple)) or not topics or \
            not all(isinstance(t, str) and t.strip() for t in topics):
        raise ParameterError('parameter cmd_vel_topics must be a non-empty list of topic names, got %s'
                             % brief(topics))
    topics = tuple(t.strip() for t in topics)
    for topic in topics:
        problem = check_topic_name(topic)
        if problem:
            raise ParameterError('parameter cmd_vel_topics: %s' % problem)
    resolved = [resolve_name(t) if resolve_name else t for t in topics]
    for i, topic in enumerate(resolved):
        if topic in resolved[:i]:
            # Two publishers on one topic would double the Twist rate.
            raise ParameterError('parameter cmd_vel_topics names %s twice' % topic)

    values = {}
    for name in ('linear_speed_mps', 'angular_speed_radps', 'max_linear_mps', 'max_angular_radps',
                 'max_linear_accel_mps2', 'max_angular_accel_radps2', 'timeout_s'):
        high = (_SPEED_BOUNDS.get(name) or LIMITS[name])[1]
        values[name] = params.positive(name, DEFAULTS[name], maximum=high)
    values['rate_hz'] = params.number('rate_hz', DEFAULTS['rate_hz'], *LIMITS['rate_hz'])
    values['stop_repeats'] = params.integer('stop_repeats', DEFAULTS['stop_repeats'], *LIMITS['stop_repeats'])
    if values['linear_speed_mps'] > values['max_linear_mps']:
        raise ParameterError('parameter linear_speed_mps (%g) exceeds max_linear_mps (%g)'
                             % (values['linear_speed_mps'], values['max_linear_mps']))
    if values['angular_speed_radps'] > values['max_angular_radps']:
        raise ParameterError('parameter angular_speed_radps (%g) exceeds max_angular_radps (%g)'
                             % (values['angular_speed_radps'], values['max_angular_radps']))
    return RobotControlConfig(cmd_vel_topics=topics, **values)
