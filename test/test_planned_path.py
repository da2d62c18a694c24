"""The planned path of a performance (sk_tracking.control.planned_path): robot control's
actions held for each segment, at the robot's speeds, and its parameters."""

import math

import media
import pytest
import yaml
from test_performance import write_perf, write_video

from sk_tracking.control.planned_path import PLAN_PARAMETERS, plan_path, planned_path_config
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.perception.performance import load_performance

ACTIONS = {'UP': 'GO', 'OUT': 'LEFT', 'DOWN': 'STOP'}


@pytest.fixture
def video(tmp_path):
    return write_video(tmp_path / 'clip.avi')


def test_planned_path_drives_each_action_for_its_segment(tmp_path, video):
    path = write_perf(tmp_path, {'video': 'clip.avi', 'segments': [
        {'name': 'go', 'class': 'UP', 'from_s': 0, 'play_s': 1.0},
        {'name': 'turn', 'class': 'OUT', 'from_s': 0, 'play_s': 0.5},
        {'name': 'go', 'class': 'UP', 'from_s': 0, 'play_s': 2.0},
        {'name': 'stop', 'class': 'DOWN', 'from_s': 0, 'play_s': 1.0},
        {'name': 'nobody', 'class': '', 'from_s': 0, 'play_s': 1.0}]})
    plan = plan_path(load_performance(path), ACTIONS.get, 0.5, math.pi)
    assert [p.action for p in plan] == ['GO', 'LEFT', 'GO', 'STOP', '']
    assert [p.distance_m for p in plan] == pytest.approx([0.5, 0.0, 1.0, 0.0, 0.0])
    assert [p.heading_deg for p in plan] == pytest.approx([0.0, 90.0, 0.0, 0.0, 0.0])
    x, y, yaw = plan[-1].end_pose
    assert (x, y, yaw) == pytest.approx((0.5, 1.0, math.pi / 2))
    assert plan[2].start_s == pytest.approx(1.5) and plan[2].end_s == pytest.approx(3.5)


def test_the_demo_performance_is_valid_and_drives_far():
    media.registry('sports2d_demo.mp4')
    perf = load_performance(media.ROOT + '/config/demo_performance.yaml')
    labels = {s.label for s in perf.segments}
    assert labels == {'UP', 'OUT', 'DOWN', ''}
    plan = plan_path(perf, ACTIONS.get, 0.5, 1.5)
    assert sum(p.distance_m for p in plan) >= 2.0
    assert sum(p.heading_deg for p in plan) >= 60.0
    assert plan[-1].action == ''  # the person leaves at the end


def test_back_and_right_drive_as_robot_control_does(tmp_path, video):
    # REP 103: RIGHT turns clockwise (negative yaw), BACK drives backwards.
    path = write_perf(tmp_path, {'video': 'clip.avi', 'segments': [
        {'name': 'right', 'class': 'IN', 'from_s': 0, 'play_s': 1.0},
        {'name': 'back', 'class': 'DOWN', 'from_s': 0, 'play_s': 1.0}]})
    plan = plan_path(load_performance(path), {'IN': 'RIGHT', 'DOWN': 'BACK'}.get, 0.5, math.pi / 2)
    assert [p.heading_deg for p in plan] == pytest.approx([-90.0, 0.0])
    assert plan[-1].end_pose == pytest.approx((0.0, 0.5, -math.pi / 2))


def lookup_of(values):
    return lambda name: values.get(name, MISSING)


def demo_plan_params(tmp_path, video, **extra):
    path = write_perf(tmp_path, {'video': 'clip.avi', 'segments': [
        {'name': 'go', 'class': 'UP', 'from_s': 0, 'play_s': 1.0},
        {'name': 'turn', 'class': 'OUT', 'from_s': 0, 'play_s': 1.0}]})
    actions = tmp_path / 'actions.yaml'
    actions.write_text(yaml.safe_dump({'mapping': {'UP': {'action': 'GO'}, 'OUT': {'action': 'LEFT'}}}))
    return dict({'performance': path, 'actions': str(actions)}, **extra)


def test_no_performance_no_plan_and_no_robot_config_read():
    assert planned_path_config(lookup_of({'robot_config': '/nonexistent/robot.yaml'})) is None


def test_the_plan_drives_at_the_robot_configs_speeds_unless_set_on_the_node(tmp_path, video):
    robot = tmp_path / 'robot.yaml'
    robot.write_text('linear_speed_mps: 0.5\nangular_speed_radps: 1.5\n')
    params = demo_plan_params(tmp_path, video, robot_config=str(robot))
    plan = planned_path_config(lookup_of(params))
    assert [p.distance_m for p in plan] == pytest.approx([0.5, 0.0])
    assert plan[1].heading_deg == pytest.approx(math.degrees(1.5))
    params['robot/linear_speed_mps'] = 0.25
    assert planned_path_config(lookup_of(params))[0].distance_m == pytest.approx(0.25)
    plan = planned_path_config(lookup_of(demo_plan_params(tmp_path, video)))  # no file: the declared defaults
    assert plan[0].distance_m == pytest.approx(PLAN_PARAMETERS.default('robot/linear_speed_mps'))


@pytest.mark.parametrize('extra, name', [
    ({'actions': '/nonexistent/actions.yaml'}, 'actions'), ({'performance': '/nonexistent/p.yaml'}, 'performance'),
    ({'robot/linear_speed_mps': -1}, 'robot/linear_speed_mps'), ({'robot/angular_speed_radps': 'fast'},
                                                                   'robot/angular_speed_radps'),
    ({'robot_config': '/nonexistent/robot.yaml'}, 'robot_config')])
def test_a_bad_plan_parameter_is_named(tmp_path, video, extra, name):
    params = demo_plan_params(tmp_path, video)
    params.update(extra)
    with pytest.raises(ParameterError, match='^parameter %s' % name):
        planned_path_config(lookup_of(params))
