"""The simulator node's parameters, read and validated without rospy."""

import collections

from sk_tracking.control.safety import speed_setting
from sk_tracking.core.params import ParameterError, Params, parse_enable, parse_float, parse_frame_id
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


def simulator_config(lookup):
    """Builds the simulator configuration from its parameters.

    Args:
        lookup: callable name -> value or MISSING.

    Raises:
        ParameterError: naming the first bad parameter.
    """
    get = Params(lookup).raw

    positive = Params(lookup).positive

    config = SimulatorConfig(
        rate_hz=Params(lookup).number('rate_hz', 50.0, minimum=MIN_RATE_HZ, maximum=1000.0),
        # 1: real time; 4: four times faster; 0: as fast as the machine allows.
        real_time_factor=parse_float(get('real_time_factor', 1.0), 'real_time_factor', minimum=0.0),
        publish_clock=parse_enable(get('publish_clock', False), 'publish_clock'),
        time_step_s=Params(lookup).number('time_step_s', DEFAULT_TIME_STEP_S, minimum=MIN_TIME_STEP_S, maximum=0.1),
        cmd_timeout_s=positive('cmd_timeout_s', 0.5, maximum=MAX_CMD_TIMEOUT_S),
        # A simulated base is a base: the safety layer's hard maxima bound its speeds.
        max_linear_mps=speed_setting(Params(lookup), 'max_linear_mps', 1.0, 'base', 'linear_mps'),
        max_angular_radps=speed_setting(Params(lookup), 'max_angular_radps', 2.0, 'base', 'angular_radps'),
        base=parse_enable(get('base', True), 'base'),
        arm=parse_enable(get('arm', True), 'arm'),
        odom_frame=parse_frame_id(get('odom_frame', 'odom'), 'odom_frame'),
        base_frame=parse_frame_id(get('base_frame', 'base_link'), 'base_frame'),
        # odom -> base_frame on /tf (and odom -> the arm's link_base on /tf_static).
        publish_tf=parse_enable(get('publish_tf', True), 'publish_tf'),
        # Step the physics to each /clock another node publishes (video-time replays).
        follow_clock=parse_enable(get('follow_clock', False), 'follow_clock'),
        # With follow_clock: publish no odometry (so acknowledge no clock) until a node
        # publishes on cmd_vel, so a replay cannot start before its commands can arrive.
        wait_for_command=parse_enable(get('wait_for_command', False), 'wait_for_command'),
        # With follow_clock: take commands, stamped with their frame's time, from here
        # (robot control's ~acted) instead of cmd_vel.
        stamped_cmd_topic=Params(lookup).topic('stamped_cmd_topic', '', optional=True),
    )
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
