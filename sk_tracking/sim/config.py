"""The simulator node's parameters, read and validated without rospy."""

import collections

from sk_tracking.params import ParameterError, Params, parse_enable, parse_float
from sk_tracking.sim.world import DEFAULT_TIME_STEP_S

SimulatorConfig = collections.namedtuple('SimulatorConfig', [
    'rate_hz', 'real_time_factor', 'publish_clock', 'time_step_s', 'cmd_timeout_s',
    'max_linear_mps', 'max_angular_radps', 'base', 'arm', 'odom_frame', 'base_frame'])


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
        rate_hz=positive('rate_hz', 50.0, maximum=1000.0),
        # 1: real time; 4: four times faster; 0: as fast as the machine allows.
        real_time_factor=parse_float(get('real_time_factor', 1.0), 'real_time_factor', minimum=0.0),
        publish_clock=parse_enable(get('publish_clock', False), 'publish_clock'),
        time_step_s=positive('time_step_s', DEFAULT_TIME_STEP_S, maximum=0.1),
        cmd_timeout_s=positive('cmd_timeout_s', 0.5),
        max_linear_mps=positive('max_linear_mps', 1.0),
        max_angular_radps=positive('max_angular_radps', 2.0),
        base=parse_enable(get('base', True), 'base'),
        arm=parse_enable(get('arm', True), 'arm'),
        odom_frame=str(get('odom_frame', 'odom')),
        base_frame=str(get('base_frame', 'base_link')),
    )
    if not (config.base or config.arm):
        raise ParameterError('parameters base and arm: at least one robot must be enabled')
    if 1.0 / config.rate_hz < config.time_step_s:
        raise ParameterError('parameter rate_hz (%g) is faster than the physics step time_step_s (%g s)'
                             % (config.rate_hz, config.time_step_s))
    for name in ('odom_frame', 'base_frame'):
        if not getattr(config, name):
            raise ParameterError('parameter %s must not be empty' % name)
    return config
