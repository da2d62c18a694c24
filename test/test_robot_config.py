"""Robot config files are read strictly; explicit parameters override the file's values."""

import glob
import os

import pytest

from sk_tracking.control.robot_config import ROBOT_CONFIG_KEYS, RobotConfigError, load_robot_config, robot_config_lookup
from sk_tracking.control.robot_control_config import robot_control_config
from sk_tracking.core.params import MISSING

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROBOTS = sorted(glob.glob(os.path.join(ROOT, 'config', 'robots', '*.yaml')))


def write(tmp_path, text):
    path = tmp_path / 'robot.yaml'
    path.write_text(text)
    return str(path)


def explicit(values):
    return lambda name: values.get(name, MISSING)


@pytest.mark.parametrize('path', ROBOTS, ids=os.path.basename)
def test_every_shipped_robot_config_loads_and_configures_robot_control(path):
    values = load_robot_config(path)
    assert set(values) <= ROBOT_CONFIG_KEYS
    robot_control_config(robot_config_lookup(explicit({'robot_config': path})))


def test_a_duplicate_key_within_bounds_is_refused_naming_file_and_line(tmp_path):
    path = write(tmp_path, 'timeout_s: 0.5\nrate_hz: 20.0\ntimeout_s: 1.5\n')
    with pytest.raises(RobotConfigError) as err:
        load_robot_config(path)
    assert str(err.value) == ("parameter robot_config: %s: line 3: key 'timeout_s' appears twice in one mapping "
                              "(first on line 1)" % path)


def test_an_unknown_key_is_refused_with_its_line(tmp_path):
    path = write(tmp_path, 'timeout_s: 0.5\ntimout_s: 1.5\n')
    with pytest.raises(RobotConfigError, match=r"robot.yaml: line 2: unknown key 'timout_s' \(robot control has"):
        load_robot_config(path)


@pytest.mark.parametrize('text', ['', '# nothing\n', '[1, 2]\n', 'just text\n'])
def test_a_file_that_is_not_a_mapping_of_settings_is_refused(tmp_path, text):
    with pytest.raises(RobotConfigError, match='must be a mapping of robot control parameters'):
        load_robot_config(write(tmp_path, text))


def test_a_missing_file_is_refused_naming_it():
    with pytest.raises(RobotConfigError, match='parameter robot_config: /nonexistent/r.yaml: cannot read'):
        load_robot_config('/nonexistent/r.yaml')


def test_explicit_parameters_win_over_the_file_which_wins_over_defaults(tmp_path):
    path = write(tmp_path, 'timeout_s: 1.0\nlinear_speed_mps: 0.2\n')
    config = robot_control_config(robot_config_lookup(explicit({'robot_config': path, 'timeout_s': 1.5})))
    assert (config.timeout_s, config.linear_speed_mps, config.rate_hz) == (1.5, 0.2, 20.0)


@pytest.mark.parametrize('value', [MISSING, '', 'none'])
def test_no_file_leaves_the_explicit_parameters_alone(value):
    values = {'timeout_s': 1.0} if value is MISSING else {'timeout_s': 1.0, 'robot_config': value}
    assert robot_config_lookup(explicit(values))('timeout_s') == 1.0
