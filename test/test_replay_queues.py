"""Input queues sized for a replay (issue #24): under use_sim_time (``rosbag play --clock``)
the detector's H_Topic and robot control's gesture subscribers keep every frame of a
bag; live, the newest frame wins; every queue is bounded."""

import pytest

from sk_tracking.control.robot_config import ROBOT_CONFIG_KEYS, RobotConfigError, robot_config_lookup
from sk_tracking.control.robot_control_config import robot_control_config
from sk_tracking.core.params import MAX_QUEUE_SIZE, MISSING, REPLAY_QUEUE_SIZE, ParameterError, Params, input_queue_size
from sk_tracking.learning.detector_config import detector_config


def lookup(values):
    return lambda name: values.get(name, MISSING)


def test_a_replay_gets_a_long_queue_and_a_live_run_its_short_one():
    assert input_queue_size(Params(lookup({})), sim_time=False, live_default=1) == 1
    assert input_queue_size(Params(lookup({})), sim_time=True, live_default=1) == REPLAY_QUEUE_SIZE
    assert REPLAY_QUEUE_SIZE >= 100  # rosbag play's own outgoing queue
    assert input_queue_size(Params(lookup({'queue_size': 7})), sim_time=True, live_default=1) == 7


@pytest.mark.parametrize('value, words', [(0, '>= 1'), (-3, '>= 1'), (MAX_QUEUE_SIZE + 1, '<= %d' % MAX_QUEUE_SIZE),
                                          (2.5, 'whole number'), (float('inf'), 'whole number'),
                                          (True, 'whole number'), ('many', 'whole number')])
def test_a_queue_is_bounded_and_a_bad_one_names_the_parameter(value, words):
    with pytest.raises(ParameterError, match='parameter queue_size must be a') as err:
        input_queue_size(Params(lookup({'queue_size': value})), sim_time=True, live_default=1)
    assert words in str(err.value)


def test_the_detector_keeps_every_frame_of_a_replay_and_the_newest_live():
    assert detector_config(lookup({'model': 'demo'})).queue_size == 1
    assert detector_config(lookup({'model': 'demo'}), sim_time=True).queue_size == REPLAY_QUEUE_SIZE
    assert detector_config(lookup({'model': 'demo', 'queue_size': 300}), sim_time=True).queue_size == 300
    with pytest.raises(ParameterError, match='parameter queue_size'):
        detector_config(lookup({'model': 'demo', 'queue_size': 0}))


def test_robot_control_keeps_every_gesture_of_a_replay():
    assert robot_control_config(lookup({})).queue_size == 10
    assert robot_control_config(lookup({}), sim_time=True).queue_size == REPLAY_QUEUE_SIZE
    with pytest.raises(ParameterError, match='parameter queue_size'):
        robot_control_config(lookup({'queue_size': 10 ** 6}), sim_time=True)


def test_a_robot_yaml_does_not_set_the_nodes_queue(tmp_path):
    assert 'queue_size' not in ROBOT_CONFIG_KEYS
    path = tmp_path / 'robot.yaml'
    path.write_text('linear_speed_mps: 0.1\nqueue_size: 5\n')
    with pytest.raises(RobotConfigError, match="line 2: unknown key 'queue_size'"):
        robot_control_config(robot_config_lookup(lookup({'robot_config': str(path)})))
    # On the node itself it is a parameter like any other.
    config = robot_control_config(robot_config_lookup(lookup({'queue_size': 5})), sim_time=True)
    assert config.queue_size == 5
