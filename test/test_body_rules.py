"""Posture ratios, the held-gesture debounce and the arm-pose angle ranges, on synthetic figures."""

import numpy as np
import pytest
from body_synthetic import H, W, figure

from sk_tracking.perception.landmarks import Pose
from sk_tracking.rules.arm_pose_rules import ArmPoseRules, arm_angles, parse_arm_pose_ranges, signed_angle_deg
from sk_tracking.rules.body import BodyRuleError, HeldGesture, PostureRules, joint_distance_ratios, pixel_points

RULES = PostureRules()
ARMS = ArmPoseRules()


def test_standing_figure_raises_nothing():
    assert RULES.raised_limbs(figure(), W, H) == set()
    assert RULES.action(figure(), W, H) == ''


def test_left_arm_raised_turns_left():
    pose = figure(left_wrist=(400, 20))
    assert RULES.raised_limbs(pose, W, H) == {'left_arm'}
    assert RULES.action(pose, W, H) == 'LEFT'


def test_right_arm_raised_turns_right():
    assert RULES.action(figure(right_wrist=(240, 20)), W, H) == 'RIGHT'


def test_left_leg_raised_goes_forward_right_leg_backward():
    # Knee lifted forward and up: the ankle comes up towards the hip.
    lifted = figure()
    lifted[Pose.LEFT_KNEE, :2] = (345 / W, 250 / H)
    lifted[Pose.LEFT_ANKLE, :2] = (345 / W, 330 / H)
    assert RULES.action(lifted, W, H) == 'GO'
    lifted = figure()
    lifted[Pose.RIGHT_KNEE, :2] = (295 / W, 250 / H)
    lifted[Pose.RIGHT_ANKLE, :2] = (295 / W, 330 / H)
    assert RULES.action(lifted, W, H) == 'BACK'


def test_two_raised_limbs_ask_for_nothing():
    assert RULES.action(figure(left_wrist=(400, 20), right_wrist=(240, 20)), W, H) == ''


def test_ratios_follow_the_manual():
    r = joint_distance_ratios(pixel_points(figure(), W, H))
    # Standing: the ankle is two shin lengths below the hip, the ratio about 4.
    assert 3.5 < r['left_leg'] < 4.5
    assert r['left_arm'] > 1


def test_invisible_limbs_do_not_count():
    pose = figure(left_wrist=(400, 20))
    pose[Pose.LEFT_WRIST, 3] = 0.1
    assert RULES.action(pose, W, H) == ''


def test_nobody_raises_nothing():
    assert RULES.raised_limbs(None, W, H) == set()


def test_held_gesture_needs_consecutive_frames():
    held = HeldGesture(3)
    assert [held.update(v) for v in ['LEFT', 'LEFT', 'LEFT', 'LEFT']] == ['', '', 'LEFT', 'LEFT']
    # A different value restarts the count; "" releases at once.
    assert [held.update(v) for v in ['RIGHT', 'RIGHT', 'RIGHT']] == ['LEFT', 'LEFT', 'RIGHT']
    assert held.update('') == ''
    assert [held.update(v) for v in ['LEFT', 'RIGHT', 'LEFT']] == ['', '', '']


def test_held_gesture_rejects_zero_frames():
    with pytest.raises(BodyRuleError, match='frames'):
        HeldGesture(0)


def test_signed_angle_sign_follows_the_arm_manual():
    # Left shoulder -> right shoulder points to -x; an elbow below (+y) is +90.
    assert signed_angle_deg((-1, 0), (0, 1)) == pytest.approx(90)
    assert signed_angle_deg((-1, 0), (0, -1)) == pytest.approx(-90)


@pytest.mark.parametrize('wrists, pose', [
    (((380, 300), (260, 300)), 'NORMAL'),
    (((400, 20), (240, 20)), 'ALL_HANDS_UP'),
    (((380, 300), (240, 20)), 'RIGHT_UP'),
    (((400, 20), (260, 300)), 'LEFT_UP'),
    (((520, 140), (120, 140)), ''),  # arms level: no pose
])
def test_arm_poses(wrists, pose):
    assert ARMS.classify(figure(*wrists), W, H) == pose


def test_akimbo_and_triangle():
    # Elbows out and down, wrists back on the hips.
    akimbo = figure(left_wrist=(380, 280), right_wrist=(260, 280), left_elbow=(430, 200), right_elbow=(210, 200))
    a = arm_angles(pixel_points(akimbo, W, H))
    assert ARMS.classify(akimbo, W, H) == 'AKIMBO', a
    # Elbows out and up, hands meeting above the head.
    tri = figure(left_wrist=(330, 30), right_wrist=(310, 30), left_elbow=(430, 70), right_elbow=(210, 70))
    assert ARMS.classify(tri, W, H) == 'TRIANGLE', arm_angles(pixel_points(tri, W, H))


def test_person_seen_from_behind_gets_no_pose():
    pose = figure()
    pose[:, 0] = 1.0 - pose[:, 0]  # sides swapped in the image
    assert ARMS.classify(pose, W, H) == ''


def test_ranges_are_parameters():
    rules = ArmPoseRules({'NORMAL': {'left_arm': [60, 80], 'right_arm': [-80, -60]}})
    assert rules.classify(figure(), W, H) == ''
    with pytest.raises(BodyRuleError, match='NORMAL: unknown angle'):
        parse_arm_pose_ranges({'NORMAL': {'left_knee': [1, 2]}})
    with pytest.raises(BodyRuleError, match='lo < hi'):
        parse_arm_pose_ranges({'NORMAL': {'left_arm': [120, 90]}})


def test_pixel_points_rejects_bad_shapes():
    with pytest.raises(BodyRuleError):
        pixel_points(np.zeros((21, 4)), W, H)
