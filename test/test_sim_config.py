"""The simulator node's parameters: defaults and one error naming each bad parameter."""

import pytest

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.sim.config import simulator_config


def config(**params):
    return simulator_config(lambda name: params.get(name, MISSING))


def test_defaults():
    c = config()
    assert (c.rate_hz, c.real_time_factor, c.publish_clock, c.cmd_timeout_s) == (50.0, 1.0, False, 0.5)
    assert c.base and c.arm and (c.odom_frame, c.base_frame) == ('odom', 'base_link')
    assert c.publish_tf is True


def test_enable_strings_and_fast_mode():
    c = config(publish_clock='enable', arm='disable', real_time_factor=0)
    assert c.publish_clock and not c.arm and c.real_time_factor == 0.0


@pytest.mark.parametrize('params, name', [
    ({'rate_hz': 0}, 'rate_hz'), ({'rate_hz': 'x'}, 'rate_hz'), ({'real_time_factor': -1}, 'real_time_factor'),
    ({'publish_clock': 'maybe'}, 'publish_clock'), ({'cmd_timeout_s': 0}, 'cmd_timeout_s'),
    ({'time_step_s': 0.5}, 'time_step_s'), ({'max_linear_mps': -0.1}, 'max_linear_mps'),
    ({'rate_hz': 500}, 'rate_hz'), ({'odom_frame': ''}, 'odom_frame'),
    ({'publish_tf': 'maybe'}, 'publish_tf'), ({'odom_frame': '/odom'}, 'odom_frame'),
    ({'base_frame': '/base_link'}, 'base_frame'),
    # bounded below, so a tick ends: 1e-300 s steps (or a tick every 1e300 s) never would
    ({'time_step_s': 1e-300}, 'time_step_s'), ({'time_step_s': 0}, 'time_step_s'),
    ({'rate_hz': 1e-300}, 'rate_hz')])
def test_bad_parameter_is_named(params, name):
    with pytest.raises(ParameterError, match='parameter %s ' % name):
        config(**params)


def test_no_robot_enabled():
    with pytest.raises(ParameterError, match='parameters base and arm'):
        config(base=False, arm=False)


def test_tf_frames_and_switch():
    c = config(publish_tf='disable', odom_frame='world_odom', base_frame='husky')
    assert (c.publish_tf, c.odom_frame, c.base_frame) == (False, 'world_odom', 'husky')
    with pytest.raises(ParameterError, match='parameters odom_frame and base_frame must differ'):
        config(odom_frame='base_link')
