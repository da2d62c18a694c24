"""The viewers' feeds without ROS: the base's path trail (odom_path) and a fixed frame (static_frame)."""

import math

import numpy as np
import pytest

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.viz.frames import frame_quaternion, quaternion_from_rpy, static_frame_config
from sk_tracking.viz.trail import PathTrail, TrailConfig, trail_config, turn_rad

ONE_TURN = (0.0, 0.0, 0.0, 1.0)


def lookup_of(values):
    return lambda name: values.get(name, MISSING)


def trail(min_step_m=0.05, min_turn_deg=5.0, max_poses=2000, publish_period_s=0.0):
    return PathTrail(TrailConfig(min_step_m, min_turn_deg, max_poses, publish_period_s))


def yaw_q(yaw_rad):
    return (0.0, 0.0, math.sin(yaw_rad / 2), math.cos(yaw_rad / 2))


def pose(x, y=0.0, yaw_rad=0.0):
    return (x, y, 0.0) + yaw_q(yaw_rad)


def xs(tr):
    return [round(p.x, 3) for p in tr.poses()]


# --- the trail ---------------------------------------------------------------------------

def test_keeps_a_pose_every_min_step_and_always_ends_at_the_newest():
    tr = trail(min_step_m=0.1)
    for i in range(26):  # 0 .. 0.25 m in 1 cm steps
        tr.update(i * 0.1, 'odom', pose(i * 0.01))
    assert xs(tr) == [0.0, 0.1, 0.2, 0.25]


def test_a_turn_in_place_is_kept_every_min_turn():
    tr = trail(min_turn_deg=9.5)
    for i in range(31):  # 0 .. 30 deg in 1 deg steps, no move
        tr.update(i * 0.1, 'odom', pose(0.0, yaw_rad=math.radians(i)))
    yaws = [round(math.degrees(2 * math.atan2(p.qz, p.qw))) for p in tr.poses()]
    assert yaws == [0, 10, 20, 30]


def test_a_standing_base_adds_nothing_and_asks_for_no_publishing():
    tr = trail()
    assert tr.update(0.0, 'odom', pose(1.0))
    for i in range(1, 50):
        assert not tr.update(i * 0.02, 'odom', pose(1.0))
    assert len(tr.poses()) == 1


def test_holds_at_most_max_poses_the_oldest_dropped():
    tr = trail(min_step_m=0.5, max_poses=5)
    for i in range(20):
        tr.update(i, 'odom', pose(i * 1.0))
    assert xs(tr) == [15.0, 16.0, 17.0, 18.0, 19.0]
    tr.update(20, 'odom', pose(19.25))  # the newest, not yet far enough to keep, still counts
    assert xs(tr) == [16.0, 17.0, 18.0, 19.0, 19.25]
    tr.update(21, 'odom', pose(19.3))
    assert xs(tr) == [16.0, 17.0, 18.0, 19.0, 19.3]


def test_publishing_waits_for_the_period_of_odometry_time_and_for_a_change():
    tr = trail(min_step_m=0.01, publish_period_s=4.0)
    due = [tr.update(t, 'odom', pose(t * 0.1)) for t in range(9)]  # odometry every second, moving
    assert due == [True, False, False, False, True, False, False, False, True]
    # a change at 9 s goes out with the first odometry 4 s after the last publishing, standing still
    assert not tr.update(9.0, 'odom', pose(2.0))
    assert not tr.update(11.0, 'odom', pose(2.0))
    assert tr.update(12.0, 'odom', pose(2.0))
    assert not tr.update(20.0, 'odom', pose(2.0))
    assert xs(tr)[-2:] == [0.8, 2.0]


def test_time_running_backwards_starts_a_new_trail_published_at_once():
    tr = trail(min_step_m=0.1, publish_period_s=10.0)
    for i in range(5):
        tr.update(100.0 + i, 'odom', pose(i * 1.0))
    assert len(tr.poses()) == 5
    assert tr.update(1.0, 'odom', pose(7.0))  # a replay started again: published though the period has not passed
    assert xs(tr) == [7.0]


def test_a_new_frame_starts_a_new_trail():
    tr = trail(min_step_m=0.1)
    for i in range(5):
        tr.update(i, 'odom', pose(i * 1.0))
    assert tr.update(5.0, 'map', pose(9.0))
    assert tr.frame_id == 'map' and xs(tr) == [9.0]


@pytest.mark.parametrize('bad', [(math.nan, 0, 0, 0, 0, 0, 1), (0, math.inf, 0, 0, 0, 0, 1), (0, 0, 0, 0, 0, 0, 0)])
def test_a_non_finite_pose_or_a_zero_quaternion_is_refused_and_changes_nothing(bad):
    tr = trail()
    tr.update(0.0, 'odom', pose(1.0))
    with pytest.raises(ValueError, match='finite'):
        tr.update(1.0, 'odom', bad)
    assert xs(tr) == [1.0]


def test_turn_rad_is_the_rotation_angle_either_quaternion_sign():
    assert turn_rad(pose_q(0.0), pose_q(math.pi / 2)) == pytest.approx(math.pi / 2)
    neg = tuple(-v for v in yaw_q(math.pi / 2))
    assert turn_rad(pose_q(0.0), pose_q(0.0, q=neg)) == pytest.approx(math.pi / 2)


def pose_q(yaw_rad, q=None):
    from sk_tracking.viz.trail import Pose
    return Pose(0.0, 0.0, 0.0, 0.0, *(q or yaw_q(yaw_rad)))


def test_trail_config_defaults_and_each_bad_parameter_named():
    assert trail_config(lookup_of({})) == TrailConfig(0.05, 5.0, 2000, 0.2)
    for name, value in [('min_step_m', 0), ('min_step_m', 11), ('min_turn_deg', -1), ('min_turn_deg', 181),
                        ('max_poses', 1), ('max_poses', 2.5), ('max_poses', 100001), ('publish_rate_hz', 0),
                        ('publish_rate_hz', 101), ('publish_rate_hz', 'fast')]:
        with pytest.raises(ParameterError, match='parameter %s' % name):
            trail_config(lookup_of({name: value}))


# --- the fixed frame ---------------------------------------------------------------------

def rotation(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def axis_rotation(axis, angle):
    c, s = math.cos(angle), math.sin(angle)
    return {'x': np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
            'y': np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
            'z': np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]


@pytest.mark.parametrize('rpy', [(0.3, 0, 0), (0, 0.4, 0), (0, 0, -1.2), (0.3, -0.7, 2.0), (-math.pi / 2, 0, -math.pi / 2)])
def test_quaternion_from_rpy_is_yaw_after_pitch_after_roll_about_fixed_axes(rpy):
    roll, pitch, yaw = rpy
    expected = axis_rotation('z', yaw) @ axis_rotation('y', pitch) @ axis_rotation('x', roll)
    q = quaternion_from_rpy(roll, pitch, yaw)
    assert np.linalg.norm(q) == pytest.approx(1.0)
    np.testing.assert_allclose(rotation(q), expected, atol=1e-12)


def test_a_quarter_roll_then_a_quarter_yaw_turn_optical_axes_to_look_along_x():
    """roll -90, yaw -90 (an optical frame, z ahead and y down, looking along the parent's +x)."""
    r = rotation(frame_quaternion(static_frame_config(lookup_of({'roll_deg': -90, 'yaw_deg': -90}))))
    np.testing.assert_allclose(r @ [0, 0, 1], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(r @ [0, 1, 0], [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(r @ [1, 0, 0], [0, -1, 0], atol=1e-12)


def test_static_frame_config_defaults_and_each_bad_parameter_named():
    config = static_frame_config(lookup_of({'x': 1.5, 'z': '2', 'yaw_deg': 45}))
    assert (config.parent_frame, config.child_frame, config.x, config.y, config.z, config.yaw_deg) == \
        ('odom', 'camera', 1.5, 0.0, 2.0, 45.0)
    for name, value in [('parent_frame', ''), ('parent_frame', '/odom'), ('child_frame', 'my camera'),
                        ('child_frame', 3), ('x', 'left'), ('x', -1001), ('y', 1001), ('z', math.nan), ('roll_deg', 361),
                        ('pitch_deg', -361), ('yaw_deg', True), ('yaw_deg', 361)]:
        with pytest.raises(ParameterError, match='parameter %s' % name):
            static_frame_config(lookup_of({name: value}))
    with pytest.raises(ParameterError, match='parent_frame and child_frame must differ'):
        static_frame_config(lookup_of({'child_frame': 'odom'}))
