"""The simulator node's parameters, declared once and read without rospy."""

import collections

from sk_tracking.control.safety import speed_parameter
from sk_tracking.core.declarations import Declaration, Lookup, Parameter
from sk_tracking.core.params import ParameterError
from sk_tracking.sim.world import DEFAULT_TIME_STEP_S

SimulatorConfig = collections.namedtuple('SimulatorConfig', [
    'rate_hz', 'real_time_factor', 'publish_clock', 'time_step_s', 'cmd_timeout_s',
    'max_linear_mps', 'max_angular_radps', 'base', 'arm', 'odom_frame', 'base_frame', 'publish_tf',
    'follow_clock', 'wait_for_command', 'stamped_cmd_topic'])

#: The base's command timeout is a safety limit: a longer silence must stop it. 5 s is
#: already far past any gesture pipeline's frame gap (robot control's own is 0.5 s).
MAX_CMD_TIMEOUT_S = 5.0

#: The shortest physics step, s (10 kHz, 42 times PyBullet's default). Each tick runs
#: ``1 / rate_hz / time_step_s`` steps: a step of 1e-300 s would never finish one tick.
MIN_TIME_STEP_S = 1e-4
#: The slowest odometry rate, Hz: a tick waits ``1 / rate_hz`` (1e-300 Hz would be forever).
MIN_RATE_HZ = 1.0


#: The simulator node's parameters. A simulated base is a base: the safety layer's hard
#: maxima bound its speeds.
SIMULATOR_PARAMETERS = Declaration('simulator', [
    Parameter('rate_hz', 'number', 50.0, 'odometry and physics ticks per second', minimum=MIN_RATE_HZ,
              maximum=1000.0, unit='Hz'),
    Parameter('real_time_factor', 'number', 1.0, '1: real time; 4: four times faster; 0: as fast as it can',
              minimum=0.0),
    Parameter('publish_clock', 'flag', False, 'publish /clock (simulated time)'),
    Parameter('time_step_s', 'number', DEFAULT_TIME_STEP_S, "PyBullet's physics step", minimum=MIN_TIME_STEP_S,
              maximum=0.1, unit='s'),
    Parameter('cmd_timeout_s', 'number', 0.5, 'no command this long: the base stops', minimum=0.0,
              maximum=MAX_CMD_TIMEOUT_S, above=True, unit='s'),
    speed_parameter('max_linear_mps', 1.0, 'base', 'linear_mps', "the base's speed limit", 'm/s'),
    speed_parameter('max_angular_radps', 2.0, 'base', 'angular_radps', "the base's turn rate limit", 'rad/s'),
    Parameter('base', 'flag', True, 'simulate the Husky base'),
    Parameter('arm', 'flag', True, 'simulate the xArm6'),
    Parameter('odom_frame', 'frame_id', 'odom', "the odometry's frame"),
    Parameter('base_frame', 'frame_id', 'base_link', "the base's frame"),
    Parameter('publish_tf', 'flag', True, 'odom -> base_frame on /tf (and odom -> link_base on /tf_static)'),
    Parameter('follow_clock', 'flag', False, 'step the physics to each /clock another node publishes (replays)'),
    Parameter('wait_for_command', 'flag', False,
              'with follow_clock: no odometry (no clock acknowledged) until a node publishes on cmd_vel'),
    Parameter('stamped_cmd_topic', 'topic', '',
              "with follow_clock: commands stamped with their frame's time (robot control's ~acted)",
              optional=True),
], 'PyBullet Husky and xArm6: odometry, TF, joint states, optionally /clock')


def simulator_config(lookup: Lookup) -> SimulatorConfig:
    """Builds the simulator configuration from its parameters (:data:`SIMULATOR_PARAMETERS`).

    Args:
        lookup: callable name -> value or MISSING.

    Raises:
        ParameterError: naming the first bad parameter, or the two that contradict each other.
    """
    config = SimulatorConfig(**SIMULATOR_PARAMETERS.read(lookup))
    if config.stamped_cmd_topic and not config.follow_clock:
        raise ParameterError('parameter stamped_cmd_topic needs follow_clock: true')
    if config.follow_clock and config.publish_clock:
        raise ParameterError('parameters follow_clock and publish_clock: the simulator either follows '
                             '/clock or publishes it, not both')
    if not (config.base or config.arm):
        raise ParameterError('parameters base and arm: at least one robot must be enabled')
    if 1.0 / config.rate_hz < config.time_step_s:
        raise ParameterError('parameter rate_hz (%g) is faster than the physics step time_step_s (%g s)'
                             % (config.rate_hz, config.time_step_s))
    if config.odom_frame == config.base_frame:
        raise ParameterError('parameters odom_frame and base_frame must differ, both are %r' % config.odom_frame)
    return config
