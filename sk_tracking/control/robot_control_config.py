"""Robot control's node parameters, declared once and read at start-up, without rospy.

Every bound is the hard one of :data:`sk_tracking.control.limits.LIMITS` (issue #17:
``timeout_s: .inf`` switched the watchdog off), written into the parameters'
declaration (:data:`ROBOT_CONTROL_PARAMETERS`); the robot YAML that may set them is read
by :mod:`sk_tracking.control.robot_config`.
"""

import collections
from typing import Any, Callable, Optional

from sk_tracking.control.limits import LIMITS, SPEED_LIMIT_OF
from sk_tracking.control.safety import speed_parameter, timing_parameters
from sk_tracking.core.declarations import Declaration, Lookup, Parameter
from sk_tracking.core.names import system_topic_problem, topic_name_problem
from sk_tracking.core.params import MAX_QUEUE_SIZE, MISSING, REPLAY_QUEUE_SIZE, ParameterError

RobotControlConfig = collections.namedtuple('RobotControlConfig', [
    'cmd_vel_topics', 'linear_speed_mps', 'angular_speed_radps', 'max_linear_mps',
    'max_angular_radps', 'max_linear_accel_mps2', 'max_angular_accel_radps2', 'timeout_s',
    'rate_hz', 'stop_repeats', 'sync_timeout_s', 'queue_size'])

#: The node's parameters that are not the robot's (a robot YAML does not set them).
NODE_ONLY = frozenset(['queue_size'])

#: The gesture queue in wall-clock time: a few frames (robot control acts on each gesture
#: in well under a frame's time; the watchdog, not the queue, bounds a stale command).
LIVE_QUEUE_SIZE = 10


def _limit(name: str, default: float, doc: str, unit: str) -> Parameter:
    """A ramp limit in (0, its hard maximum in :data:`LIMITS`], tunable live."""
    low, high = LIMITS[name]
    return Parameter(name, 'number', default, doc, minimum=low, maximum=high, above=True, unit=unit, tunable=True)


#: Robot control's parameters (defaults: the Summit XL of the report, see
#: config/robots/summit_xl.yaml). Robot control drives a 'base' of the safety layer: its
#: speed bounds and timing bounds are the layer's. The speeds and limits are tunable live,
#: never above the values the node started with (the robot's own limits:
#: :meth:`sk_tracking.control.robot_control.RobotControl.tunables`).
ROBOT_CONTROL_PARAMETERS = Declaration.combine('robot_control', [
    Declaration('robot', [
        Parameter('robot_config', 'text', '',
                  'a robot YAML (config/robots/*.yaml) whose values apply where no parameter is set '
                  '("" or none: no file)'),
        Parameter('cmd_vel_topics', 'topics', ('cmd_vel', '/summit_xl_control/cmd_vel'),
                  'the Twist topics, each given every command'),
        speed_parameter('linear_speed_mps', 0.1, 'base', 'linear_mps', 'GO/BACK speed (at most max_linear_mps)',
                        'm/s', tunable=True),
        speed_parameter('angular_speed_radps', 0.1, 'base', 'angular_radps',
                        'LEFT/RIGHT turn rate (at most max_angular_radps)', 'rad/s', tunable=True),
        speed_parameter('max_linear_mps', 0.5, 'base', 'linear_mps', 'limit on |linear.x| of every Twist', 'm/s',
                        tunable=True),
        speed_parameter('max_angular_radps', 1.0, 'base', 'angular_radps', 'limit on |angular.z| of every Twist',
                        'rad/s', tunable=True),
        _limit('max_linear_accel_mps2', 0.5, 'ramp limit when speeding up', 'm/s^2'),
        _limit('max_angular_accel_radps2', 1.0, 'ramp limit when turning faster', 'rad/s^2'),
    ]),
    # The backstop: not shorter than the video-time publisher's own wait for a slow node.
    timing_parameters({'sync_timeout_s': 10.0}),
    Declaration('input', [
        Parameter('queue_size', 'integer', LIVE_QUEUE_SIZE,
                  'the gesture queue (%d under /use_sim_time when not set: every gesture of a replay)'
                  % REPLAY_QUEUE_SIZE, minimum=1, maximum=MAX_QUEUE_SIZE),
    ]),
], 'drives a mobile base from the actions on gesture: watchdog, limits, zero on stop')


def check_topic_name(name: Any) -> Optional[str]:
    """Why ``name`` is not a legal ROS topic name, or None (:func:`sk_tracking.core.names.topic_name_problem`)."""
    return topic_name_problem(name)


def _replay_lookup(lookup: Lookup) -> Lookup:
    """``lookup`` with the replay's gesture queue where ``queue_size`` is not set."""
    def replay(name: str) -> Any:
        value = lookup(name)
        return REPLAY_QUEUE_SIZE if name == 'queue_size' and value is MISSING else value
    return replay


def robot_control_config(lookup: Lookup, resolve_name: Optional[Callable[[str], str]] = None,
                         sim_time: bool = False) -> RobotControlConfig:
    """Reads and validates the robot control node's parameters (:data:`ROBOT_CONTROL_PARAMETERS`).

    Args:
        lookup: callable name -> value or MISSING.
        resolve_name: optional callable topic -> fully resolved name (the node passes
            rospy.resolve_name), so that two spellings of one topic count as one.
        sim_time: the node runs with ``/use_sim_time``: ``queue_size`` (the gesture
            subscriber's queue) defaults to a replay's, every gesture of a bag kept
            (:data:`sk_tracking.core.params.REPLAY_QUEUE_SIZE`).

    Raises:
        ParameterError: naming the first bad parameter; a value beyond its bound in
            :data:`LIMITS` is one, and so is a speed above its limit.
    """
    v = ROBOT_CONTROL_PARAMETERS.read(_replay_lookup(lookup) if sim_time else lookup)
    topics = v.cmd_vel_topics
    resolved = [resolve_name(t) if resolve_name else t for t in topics]
    for topic in resolved:
        problem = system_topic_problem(topic)  # "clock" in the root namespace is /clock
        if problem:
            raise ParameterError('parameter cmd_vel_topics: %s' % problem)
    for i, topic in enumerate(resolved):
        if topic in resolved[:i]:
            # Two publishers on one topic would double the Twist rate.
            raise ParameterError('parameter cmd_vel_topics names %s twice' % topic)
    for speed, limit in SPEED_LIMIT_OF.items():
        if v[speed] > v[limit]:
            raise ParameterError('parameter %s (%g) exceeds %s (%g)' % (speed, v[speed], limit, v[limit]))
    return RobotControlConfig(**{name: v[name] for name in RobotControlConfig._fields})
