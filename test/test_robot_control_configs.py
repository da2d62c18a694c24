"""Every robot config shipped in config/robots is accepted by robot control's parameter checks."""

import glob
import os

import pytest
import yaml

from sk_tracking.control.robot_control_config import robot_control_config
from sk_tracking.core.params import MISSING

ROBOTS = sorted(glob.glob(os.path.join(os.path.dirname(__file__), '..', 'config', 'robots', '*.yaml')))


def test_robot_configs_exist():
    assert {os.path.basename(p) for p in ROBOTS} >= {'summit_xl.yaml', 'summit_xl_slow.yaml', 'sim_husky.yaml'}


@pytest.mark.parametrize('path', ROBOTS, ids=os.path.basename)
def test_robot_config_is_valid(path):
    with open(path, encoding='utf-8') as stream:
        params = yaml.safe_load(stream)
    config = robot_control_config(lambda name: params.get(name, MISSING))
    unknown = set(params) - set(config._fields)
    assert not unknown, 'keys robot control does not read: %s' % unknown


def test_summit_configs_keep_report_speeds():
    by_name = {os.path.basename(p): p for p in ROBOTS}
    for name, linear in (('summit_xl.yaml', 0.1), ('summit_xl_slow.yaml', 0.05)):
        with open(by_name[name], encoding='utf-8') as stream:
            params = yaml.safe_load(stream)
        assert params['linear_speed_mps'] == linear and params['angular_speed_radps'] == 0.1
        assert params['cmd_vel_topics'] == ['cmd_vel', '/summit_xl_control/cmd_vel']
