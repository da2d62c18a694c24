"""Arm pose -> joint targets from YAML; back to reset after the hold time, by the clock."""

import math
import os

import pytest

from sk_tracking.rules.arm_poses import ArmConfigError, ArmPoseCommander, load_arm_config, parse_arm_config

CONFIG = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'config', 'arm_poses.yaml')


def config():
    return load_arm_config(CONFIG)


def test_yaml_has_the_arm_manual_targets():
    c = config()
    assert c.joint_names == ('joint1', 'joint2', 'joint3', 'joint4', 'joint5', 'joint6')
    assert c.reset_deg == (0, 0, 0, 0, 0, -45)
    assert c.poses_deg['RIGHT_UP'] == (90, 80, 0, -90, -90, -45)
    assert c.poses_deg['TRIANGLE'] == (0, 90, -120, 50, 0, -45)


def test_joint_names_match_the_simulated_arm():
    import pybullet_data
    urdf = open(os.path.join(pybullet_data.getDataPath(), 'xarm', 'xarm6_robot.urdf')).read()
    for name in config().joint_names:
        assert '<joint name="%s" type="revolute"' % name in urdf


def test_returns_to_reset_after_hold_time_while_frames_keep_arriving():
    c = config()
    cmd = ArmPoseCommander(c)
    published = []
    t = 100.0
    # 30 frames/s of ALL_HANDS_UP for 5 s: the pose fires once (after hold_frames),
    # the reset comes hold_s later although the frames never stop.
    while t < 105.0:
        out = cmd.on_pose('ALL_HANDS_UP', t)
        if out is not None:
            published.append((round(t - 100.0, 3), out.pose))
        t += 1.0 / 30
    assert [p for _, p in published] == ['ALL_HANDS_UP', 'reset']
    fired, reset = published[0][0], published[1][0]
    assert reset - fired == pytest.approx(c.hold_s, abs=1.0 / 30 + 1e-9)
    # Leaving the pose re-arms it.
    cmd.on_pose('NORMAL', t)
    fired = [cmd.on_pose('LEFT_UP', t + i / 30.0) for i in range(3)]
    assert fired[-1].pose == 'LEFT_UP'
    assert fired[-1].positions_rad[0] == pytest.approx(math.radians(-90))


def test_timer_resets_when_frames_stop():
    cmd = ArmPoseCommander(config())
    for i in range(3):
        cmd.on_pose('TRIANGLE', float(i))
    assert cmd.tick(2.5) is None
    assert cmd.tick(2.0 + config().hold_s).pose == 'reset'


def test_normal_and_unknown_do_not_move():
    cmd = ArmPoseCommander(config())
    assert all(cmd.on_pose(p, i) is None for i, p in enumerate(['NORMAL'] * 5 + [''] * 5))


def test_bad_config_is_named():
    with pytest.raises(ArmConfigError, match='poses.RIGHT_UP'):
        parse_arm_config({'joint_names': ['a', 'b'], 'reset': [0, 0], 'poses': {'RIGHT_UP': [1]}})
    with pytest.raises(ArmConfigError, match='unknown pose'):
        parse_arm_config({'joint_names': ['a'], 'reset': [0], 'poses': {'WAVE': [1]}})
    with pytest.raises(ArmConfigError, match='outside its limits'):
        parse_arm_config({'joint_names': ['a'], 'joint_limits_deg': [[-10, 10]], 'reset': [0],
                          'poses': {'RIGHT_UP': [90]}})
    with pytest.raises(ArmConfigError, match='hold_s'):
        parse_arm_config({'joint_names': ['a'], 'reset': [0], 'poses': {'RIGHT_UP': [9]}, 'hold_s': 0})
