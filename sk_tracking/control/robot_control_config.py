"""Robot control's node parameters, read once at start-up and validated, without rospy.

Every value is checked against its hard bound in :data:`sk_tracking.control.limits.LIMITS`
(issue #17: ``timeout_s: .inf`` switched the watchdog off); the robot YAML that may set
them is read by :mod:`sk_tracking.control.robot_config`.
"""

import collections

from sk_tracking.control.limits import LIMITS, bounds_of
from sk_tracking.core.config_files import brief
from sk_tracking.core.names import system_topic_problem, topic_name_problem
from sk_tracking.core.params import ParameterError, Params, input_queue_size

RobotControlConfig = collections.namedtuple('RobotControlConfig', [
    'cmd_vel_topics', 'linear_speed_mps', 'angular_speed_radps', 'max_linear_mps',
    'max_angular_radps', 'max_linear_accel_mps2', 'max_angular_accel_radps2', 'timeout_s',
    'rate_hz', 'stop_repeats', 'sync_timeout_s', 'queue_size'])

#: The node's parameters that are not the robot's (a robot YAML does not set them).
NODE_ONLY = frozenset(['queue_size'])

#: The gesture queue in wall-clock time: a few frames (robot control acts on each gesture
#: in well under a frame's time; the watchdog, not the queue, bounds a stale command).
LIVE_QUEUE_SIZE = 10

DEFAULT_CMD_VEL_TOPICS = ('cmd_vel', '/summit_xl_control/cmd_vel')

#: Parameter defaults (the Summit XL of the report; see config/robots/summit_xl.yaml).
DEFAULTS = {'linear_speed_mps': 0.1, 'angular_speed_radps': 0.1, 'max_linear_mps': 0.5,
            'max_angular_radps': 1.0, 'max_linear_accel_mps2': 0.5, 'max_angular_accel_radps2': 1.0,
            'timeout_s': 0.5, 'rate_hz': 20.0, 'stop_repeats': 3, 'sync_timeout_s': 10.0}


def check_topic_name(name):
    """Why ``name`` is not a legal ROS topic name, or None (:func:`sk_tracking.core.names.topic_name_problem`)."""
    return topic_name_problem(name)


def robot_control_config(lookup, resolve_name=None, sim_time=False):
    """Reads and validates the robot control node's parameters, bounds included.

    Args:
        lookup: callable name -> value or MISSING.
        resolve_name: optional callable topic -> fully resolved name (the node passes
            rospy.resolve_name), so that two spellings of one topic count as one.
        sim_time: the node runs with ``/use_sim_time``: ``queue_size`` (the gesture
            subscriber's queue) defaults to a replay's, every gesture of a bag kept
            (:func:`sk_tracking.core.params.input_queue_size`).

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
    for topic in resolved:
        problem = system_topic_problem(topic)  # "clock" in the root namespace is /clock
        if problem:
            raise ParameterError('parameter cmd_vel_topics: %s' % problem)
    for i, topic in enumerate(resolved):
        if topic in resolved[:i]:
            # Two publishers on one topic would double the Twist rate.
            raise ParameterError('parameter cmd_vel_topics names %s twice' % topic)

    values = {}
    for name in ('linear_speed_mps', 'angular_speed_radps', 'max_linear_mps', 'max_angular_radps',
                 'max_linear_accel_mps2', 'max_angular_accel_radps2', 'timeout_s', 'sync_timeout_s'):
        high = bounds_of(name)[1]
        values[name] = params.positive(name, DEFAULTS[name], maximum=high)
    values['rate_hz'] = params.number('rate_hz', DEFAULTS['rate_hz'], *LIMITS['rate_hz'])
    values['stop_repeats'] = params.integer('stop_repeats', DEFAULTS['stop_repeats'], *LIMITS['stop_repeats'])
    if values['linear_speed_mps'] > values['max_linear_mps']:
        raise ParameterError('parameter linear_speed_mps (%g) exceeds max_linear_mps (%g)'
                             % (values['linear_speed_mps'], values['max_linear_mps']))
    if values['angular_speed_radps'] > values['max_angular_radps']:
        raise ParameterError('parameter angular_speed_radps (%g) exceeds max_angular_radps (%g)'
                             % (values['angular_speed_radps'], values['max_angular_radps']))
    values['queue_size'] = input_queue_size(params, sim_time, LIVE_QUEUE_SIZE)
    return RobotControlConfig(cmd_vel_topics=topics, **values)
