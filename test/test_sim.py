"""The PyBullet simulator without ROS: the Husky follows velocity commands, the xarm6 joint targets."""

import math
import time

import pytest

from sk_tracking.sim import Arm, ArmError, DiffDriveBase, JointTrajectory, JointTrajectoryError, SimWorld
from sk_tracking.sim.base import POSE_COVARIANCE, TWIST_COVARIANCE, WHEEL_JOINTS

XARM6_JOINTS = ('joint1', 'joint2', 'joint3', 'joint4', 'joint5', 'joint6')


@pytest.fixture
def world():
    with SimWorld() as w:
        yield w


def drive(world, base, linear_mps, angular_radps, seconds, period_s=0.05):
    """Sends the command every period_s (as robot control does) for ``seconds``."""
    for _ in range(int(round(seconds / period_s))):
        base.set_twist(linear_mps, angular_radps)
        world.run_for(period_s)


# --- base ----------------------------------------------------------------------------------

def test_go_for_2_s_moves_forward_along_x(world):
    base = DiffDriveBase(world)
    world.run_for(0.5)  # settle on the ground
    drive(world, base, 0.1, 0.0, 2.0)
    odom = base.odometry()
    assert 0.15 < odom.x_m < 0.25, odom
    assert abs(odom.y_m) < 0.02 and abs(odom.yaw_rad) < 0.02, odom
    assert odom.linear_mps == pytest.approx(0.1, abs=0.03)


def test_back_moves_negative_x(world):
    base = DiffDriveBase(world)
    world.run_for(0.5)
    drive(world, base, -0.1, 0.0, 2.0)
    assert base.odometry().x_m < -0.15


def test_left_turns_counter_clockwise(world):
    base = DiffDriveBase(world)
    world.run_for(0.5)
    drive(world, base, 0.0, 0.5, 2.0)
    odom = base.odometry()
    assert odom.yaw_rad > 0.7, odom           # about 1 rad commanded, less the spin-up
    assert odom.angular_radps == pytest.approx(0.5, abs=0.1)
    assert math.hypot(odom.x_m, odom.y_m) < 0.3, odom


def test_right_turns_clockwise(world):
    base = DiffDriveBase(world)
    world.run_for(0.5)
    drive(world, base, 0.0, -0.5, 2.0)
    assert base.odometry().yaw_rad < -0.7


def test_odometry_is_relative_to_start_pose(world):
    base = DiffDriveBase(world, position=(3.0, -1.0), yaw_rad=math.pi / 2)
    world.run_for(0.5)
    drive(world, base, 0.1, 0.0, 2.0)
    odom = base.odometry()
    assert odom.x_m > 0.15 and abs(odom.y_m) < 0.02 and abs(odom.yaw_rad) < 0.02, odom


def test_base_stops_when_commands_go_silent(world):
    base = DiffDriveBase(world, cmd_timeout_s=0.5)
    world.run_for(0.5)
    drive(world, base, 0.3, 0.0, 1.0)
    assert base.odometry().linear_mps > 0.2
    world.run_for(0.4)
    assert base.command == (0.3, 0.0)  # still within the timeout
    world.run_for(0.2)
    assert base.command == (0.0, 0.0)
    world.run_for(1.0)
    x = base.odometry().x_m
    world.run_for(1.0)
    assert abs(base.odometry().x_m - x) < 0.005
    assert abs(base.odometry().linear_mps) < 0.01


def turned_in_place(world, base, angular_radps, seconds=4.0):
    """Distance (m) base_link moved and angle (rad, unwrapped) it turned in a turn from rest."""
    world.run_for(0.5)
    start = previous = base.odometry()
    turned_rad = 0.0
    for _ in range(int(round(seconds / 0.05))):
        drive(world, base, 0.0, angular_radps, 0.05)
        now = base.odometry()
        turned_rad += math.atan2(math.sin(now.yaw_rad - previous.yaw_rad), math.cos(now.yaw_rad - previous.yaw_rad))
        previous = now
    return math.hypot(now.x_m - start.x_m, now.y_m - start.y_m), turned_rad


@pytest.mark.parametrize('angular_radps', [0.5, -0.5, 1.0])
def test_turn_in_place_stays_in_place(world, angular_radps):
    moved_m, turned_rad = turned_in_place(world, DiffDriveBase(world), angular_radps)
    print('4 s at %+.1f rad/s: base_link moved %.3f m, turned %.2f rad' % (angular_radps, moved_m, turned_rad))
    assert moved_m < 0.05
    assert turned_rad * angular_radps > 0 and abs(turned_rad) > 1.3


def test_unbalanced_wheel_grip_turns_about_the_rear_axle(world):
    """The cause of the old drift: husky.urdf's rear-heavy chassis with one friction on every wheel."""
    moved_m, _ = turned_in_place(world, DiffDriveBase(world, balance_grip=False), 0.5)
    assert moved_m > 0.2


def test_balanced_grip_lowers_the_heavier_rear_axle_friction(world):
    friction = DiffDriveBase(world).wheel_friction
    assert friction['front_left_wheel'] == friction['front_right_wheel'] == 1.0  # husky.urdf's
    assert friction['rear_left_wheel'] == friction['rear_right_wheel'] == pytest.approx(0.656, abs=0.01)
    assert set(DiffDriveBase(world, position=(5, 5), balance_grip=False).wheel_friction.values()) == {1.0}


def test_state_is_base_link_above_the_ground_in_the_start_frame(world):
    base = DiffDriveBase(world, position=(3.0, -1.0), yaw_rad=math.pi / 2)
    world.run_for(0.5)
    state = base.state()
    assert state.position_m == pytest.approx((0.0, 0.0, 0.1449), abs=0.003)  # husky.urdf's chassis_joint height
    assert math.sqrt(sum(q * q for q in state.orientation_xyzw)) == pytest.approx(1.0)
    assert state.orientation_xyzw == pytest.approx((0, 0, 0, 1), abs=0.003)
    drive(world, base, 0.3, 0.0, 1.0)
    state, odom = base.state(), base.odometry()
    assert state.position_m[0] > 0.15 and abs(state.position_m[1]) < 0.01  # along its own heading
    assert state.linear_mps[0] == pytest.approx(0.3, abs=0.05) and abs(state.linear_mps[1]) < 0.01
    assert (odom.x_m, odom.y_m, odom.linear_mps) == (state.position_m[0], state.position_m[1], state.linear_mps[0])
    assert base.pose_quaternion() == state.orientation_xyzw


def test_to_odom_places_world_points_relative_to_the_start_pose(world):
    base = DiffDriveBase(world, position=(1.0, 2.0), yaw_rad=math.pi / 2)
    position, orientation = base.to_odom((1.0, 3.0, 0.5), (0, 0, 0, 1))
    assert position == pytest.approx((1.0, 0.0, 0.5), abs=1e-6)  # 1 m ahead of the start
    assert orientation == pytest.approx((0, 0, -math.sqrt(0.5), math.sqrt(0.5)), abs=1e-6)


def test_wheel_state_names_the_urdf_wheel_joints_and_rolls_forward(world):
    base = DiffDriveBase(world)
    world.run_for(0.5)
    before = base.wheel_state()
    assert before.names == WHEEL_JOINTS == ('front_left_wheel', 'rear_left_wheel', 'front_right_wheel',
                                            'rear_right_wheel')
    drive(world, base, 0.2, 0.0, 2.0)
    after = base.wheel_state()
    for name, p0, p1, v in zip(after.names, before.positions, after.positions, after.velocities):
        assert p1 - p0 == pytest.approx(0.4 / 0.17775, rel=0.15), name  # 0.4 m on 0.178 m wheels
        assert v == pytest.approx(0.2 / 0.17775, rel=0.15), name


def test_odometry_covariances_are_small_positive_and_diagonal():
    for matrix in (POSE_COVARIANCE, TWIST_COVARIANCE):
        assert len(matrix) == 36
        diagonal = [matrix[7 * i] for i in range(6)]
        assert all(0 < v <= 1e-4 for v in diagonal)
        assert sum(abs(v) for v in matrix) == pytest.approx(sum(diagonal))


def test_commands_are_clamped_and_nan_is_zero(world):
    base = DiffDriveBase(world, max_linear_mps=0.5, max_angular_radps=1.0)
    base.set_twist(5.0, -9.0)
    assert base.command == (0.5, -1.0)
    base.set_twist(float('nan'), 0.2)
    assert base.command == (0.0, 0.2)


def test_faster_than_real_time(world):
    base = DiffDriveBase(world)
    Arm(world)
    start = time.perf_counter()
    drive(world, base, 0.1, 0.1, 2.0)
    factor = 2.0 / (time.perf_counter() - start)
    print('real-time factor with base and arm: %.1f' % factor)
    assert factor > 1.0


# --- arm -------------------------------------------------------------------------------------

def test_arm_joint_names_are_the_urdf_names(world):
    assert Arm(world).joint_names == XARM6_JOINTS


def test_arm_reaches_target_within_tolerance(world):
    arm = Arm(world)
    target = {'joint1': 0.8, 'joint2': -0.4, 'joint3': -0.6, 'joint4': 0.3, 'joint5': 0.5, 'joint6': -1.0}
    arm.set_targets(target)
    world.run_for(3.0)
    state = arm.joint_state()
    for name, position in zip(state.names, state.positions):
        assert position == pytest.approx(target[name], abs=0.02), name
    assert max(abs(v) for v in state.velocities) < 0.05


def test_arm_partial_target_keeps_other_joints(world):
    arm = Arm(world)
    arm.set_targets({'joint1': 0.5})
    world.run_for(2.0)
    positions = dict(zip(*arm.joint_state()[:2]))
    assert positions['joint1'] == pytest.approx(0.5, abs=0.02)
    assert positions['joint4'] == pytest.approx(0.0, abs=0.02)


def test_arm_follows_trajectory_in_time(world):
    arm = Arm(world)
    arm.follow(['joint1'], [((0.5,), 1.0), ((1.0,), 2.0)])
    world.run_for(0.5)
    mid = dict(zip(*arm.joint_state()[:2]))['joint1']
    assert 0.1 < mid < 0.4, mid  # on the way, not jumped to the end
    world.run_for(3.0)
    assert dict(zip(*arm.joint_state()[:2]))['joint1'] == pytest.approx(1.0, abs=0.02)


def test_arm_refuses_unknown_joint_and_out_of_limit_target(world):
    arm = Arm(world)
    with pytest.raises(ArmError, match='unknown joint.*elbow'):
        arm.set_targets({'elbow': 0.1})
    with pytest.raises(ArmError, match=r'joint joint2 target 3\.0 outside its limits'):
        arm.set_targets({'joint2': 3.0})
    with pytest.raises(ArmError, match='joint3'):
        arm.follow(['joint3'], [((1.0,), 1.0)])
    assert arm.targets == dict.fromkeys(XARM6_JOINTS, 0.0)


# --- trajectory sampling ------------------------------------------------------------------------

def test_trajectory_interpolates_from_start():
    traj = JointTrajectory(['a', 'b'], [((1.0, 2.0), 1.0), ((3.0, 2.0), 3.0)], (0.0, 0.0), start_s=10.0)
    assert traj.sample(10.5) == pytest.approx((0.5, 1.0))
    assert traj.sample(12.0) == pytest.approx((2.0, 2.0))
    assert traj.sample(99.0) == (3.0, 2.0)


def test_trajectory_with_zero_time_jumps_to_point():
    traj = JointTrajectory(['a'], [((1.0,), 0.0)], (0.0,), start_s=0.0)
    assert traj.sample(0.0) == (1.0,)


@pytest.mark.parametrize('names, points, message', [
    ([], [((1.0,), 1.0)], 'no joint_names'),
    (['a', 'a'], [((1.0, 1.0), 1.0)], 'repeats a joint name'),
    (['a'], [], 'no points'),
    (['a'], [((1.0, 2.0), 1.0)], 'point 0 has 2 positions for 1 joints'),
    (['a'], [((float('nan'),), 1.0)], 'point 0 has a position that is not a finite number'),
    (['a'], [((1.0,), 2.0), ((1.0,), 1.0)], 'point 1: time_from_start 1 s is before')])
def test_trajectory_validation(names, points, message):
    with pytest.raises(JointTrajectoryError, match=message):
        JointTrajectory(names, points, [0.0] * len(names), 0.0)


# --- following another clock (video time) ----------------------------------------------------

def follow(times_s, commands, pause_s=0.0):
    """Steps a fresh world to each time of ``times_s`` (run_until), setting the command of that
    time after reaching it, as the simulator node does in video time; returns the odometry."""
    with SimWorld() as w:
        base = DiffDriveBase(w)
        for t, (linear, angular) in zip(times_s, commands):
            w.run_until(t)
            base.set_twist(linear, angular)
            if pause_s:
                time.sleep(pause_s)  # a slow machine: wall time between clock messages
        return base.odometry(), w.steps


def test_run_until_follows_a_clock_the_same_way_however_fast_it_comes():
    times = [k / 30.0 for k in range(60)]
    commands = [(0.5, 0.0)] * 20 + [(0.0, 1.5)] * 20 + [(0.5, 0.0)] * 20
    fast, steps = follow(times, commands)
    slow, _ = follow(times, commands, pause_s=0.005)
    assert fast == slow  # bit for bit
    assert steps == round(times[-1] * 240)
    assert fast.x_m > 0.2 and fast.yaw_rad > 0.5


def test_run_until_never_steps_back(world):
    assert world.run_until(0.5) == 120
    assert world.run_until(0.25) == 0
    assert world.time_s == pytest.approx(0.5)


def test_timeout_counts_in_simulated_time_by_default(world):
    base = DiffDriveBase(world, cmd_timeout_s=0.5)
    base.set_twist(0.5, 0.0)
    time.sleep(0.6)  # wall time passes, simulated time does not
    assert base.command == (0.5, 0.0)
    world.run_until(0.6)
    assert base.command == (0.0, 0.0)


def sim_config(**params):
    from sk_tracking.core.params import MISSING
    from sk_tracking.sim.config import simulator_config
    return simulator_config(lambda name: params.get(name, MISSING))


@pytest.mark.parametrize('value', [float('inf'), float('nan'), 0, -1, 5.01, 30])
def test_command_timeout_has_a_hard_upper_bound(value):
    from sk_tracking.core.params import ParameterError
    with pytest.raises(ParameterError, match='parameter cmd_timeout_s '):
        sim_config(cmd_timeout_s=value)


def test_command_timeout_up_to_5_s_is_accepted():
    assert sim_config(cmd_timeout_s=5.0).cmd_timeout_s == 5.0


def test_follow_clock_parameters():
    from sk_tracking.core.params import ParameterError
    c = sim_config(follow_clock=True, wait_for_command=True, stamped_cmd_topic='/robot_control/acted')
    assert c.follow_clock and c.wait_for_command and c.stamped_cmd_topic == '/robot_control/acted'
    with pytest.raises(ParameterError, match='follow_clock and publish_clock'):
        sim_config(follow_clock=True, publish_clock=True)
    with pytest.raises(ParameterError, match='stamped_cmd_topic needs follow_clock'):
        sim_config(stamped_cmd_topic='/x')
