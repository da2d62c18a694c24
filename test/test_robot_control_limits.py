"""Robot control refuses a turn rate above its own angular limit, in both places it is set.

``angular_speed_radps`` (the LEFT/RIGHT turn rate) above ``max_angular_radps`` is a
configuration that could never be driven as written: the constructor refuses it with a
ValueError, and the node's config builder refuses the parameters with a ParameterError
naming them, before any RobotControl exists.
"""

import pytest

from sk_tracking.control.robot_control import RobotControl
from sk_tracking.control.robot_control_config import robot_control_config
from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.params import MISSING, ParameterError


def lookup_of(values):
    return lambda name: values.get(name, MISSING)


def test_the_constructor_refuses_a_turn_rate_above_the_angular_limit():
    with pytest.raises(ValueError, match='angular_speed_radps 1.5 exceeds max_angular_radps 1'):
        RobotControl(lambda velocity: None, angular_speed_radps=1.5, max_angular_radps=1.0)


def test_the_constructor_takes_a_turn_rate_at_the_angular_limit():
    control = RobotControl(lambda velocity: None, angular_speed_radps=1.0, max_angular_radps=1.0)
    assert control.angular_speed_radps == control.max_angular_radps == 1.0


def test_the_config_builder_refuses_a_turn_rate_above_the_angular_limit_naming_both():
    with pytest.raises(ParameterError) as info:
        robot_control_config(lookup_of({'angular_speed_radps': 1.5, 'max_angular_radps': 1.0}))
    assert str(info.value) == 'parameter angular_speed_radps (1.5) exceeds max_angular_radps (1)'
    assert isinstance(info.value, ConfigurationError)  # the node's build_or_exit: one line, exit 2


def test_the_config_builder_refuses_the_default_limit_exceeded():
    # max_angular_radps left at its default (1.0): a faster turn alone is refused too.
    with pytest.raises(ParameterError, match='angular_speed_radps .*exceeds max_angular_radps'):
        robot_control_config(lookup_of({'angular_speed_radps': 2.0}))


def test_the_config_builder_takes_a_turn_rate_at_the_angular_limit():
    config = robot_control_config(lookup_of({'angular_speed_radps': 1.5, 'max_angular_radps': 1.5}))
    assert config.angular_speed_radps == config.max_angular_radps == 1.5
