"""Arm poses, posture and rc-car states on real people (../shared/media and registry media).

For the videos, each frame's expected label comes from a measurement the rules do not
use: the height of each wrist above its own shoulder, in torso lengths (shoulder
midpoint to hip midpoint), and the wrist's sideways offset. The arm-pose rules use upper
arm and elbow angles instead; the posture rules use hip distances.

- "clearly up": both wrists more than 0.5 torso above their shoulders -> ALL_HANDS_UP,
  both arms raised.
- "clearly down": both wrists more than 0.8 torso below their shoulders and within 0.35
  torso sideways (20 degrees off vertical; the manual's NORMAL ends at 30) -> NORMAL, no arm raised.
- every other frame (arms on their way) must not contradict the geometry: no NORMAL
  with a wrist 0.25 torso above its shoulder, no ALL_HANDS_UP with one 0.25 below, and
  no one-arm pose (both arms move together in these videos).

Frames count only where shoulders, wrists and hips are at least 0.7 visible (the
registry video's person turns away at the end, and the angles mean nothing then).
"""

import glob
import os

import numpy as np
import pytest
from body_landmarks import photo, video
from media import registry, shared

from sk_tracking.control.rccar import WristStates, rc_command
from sk_tracking.perception.landmarks import Pose
from sk_tracking.rules.arm_pose_rules import ArmPoseRules
from sk_tracking.rules.body import HeldGesture, PostureRules, pixel_points

ARMS = ArmPoseRules()
POSTURE = PostureRules()
WRISTS = WristStates()
VISIBLE = (Pose.LEFT_SHOULDER, Pose.RIGHT_SHOULDER, Pose.LEFT_WRIST, Pose.RIGHT_WRIST,
           Pose.LEFT_HIP, Pose.RIGHT_HIP)


pytestmark = pytest.mark.slow  # real media through MediaPipe over many frames: make test only, not make test-fast


def geometry(pose, width, height):
    """(left_up, right_up, left_out, right_out) in torso lengths, or None if not visible."""
    if pose is None or min(pose[i, 3] for i in VISIBLE) < 0.7:
        return None
    p = pixel_points(pose, width, height)
    shoulders = (p[Pose.LEFT_SHOULDER] + p[Pose.RIGHT_SHOULDER]) / 2
    hips = (p[Pose.LEFT_HIP] + p[Pose.RIGHT_HIP]) / 2
    torso = float(np.hypot(*(shoulders - hips)))
    left_up = (p[Pose.LEFT_SHOULDER, 1] - p[Pose.LEFT_WRIST, 1]) / torso
    right_up = (p[Pose.RIGHT_SHOULDER, 1] - p[Pose.RIGHT_WRIST, 1]) / torso
    left_out = (p[Pose.LEFT_WRIST, 0] - p[Pose.LEFT_SHOULDER, 0]) / torso
    right_out = (p[Pose.RIGHT_SHOULDER, 0] - p[Pose.RIGHT_WRIST, 0]) / torso
    return left_up, right_up, left_out, right_out


def expected_label(geo):
    left_up, right_up, left_out, right_out = geo
    if left_up > 0.5 and right_up > 0.5:
        return 'up'
    if left_up < -0.8 and right_up < -0.8 and abs(left_out) < 0.35 and abs(right_out) < 0.35:
        return 'down'
    return 'between'


def check_frame(index, pose, width, height):
    """Asserts one frame against its expected label; returns the label (None: not visible)."""
    geo = geometry(pose, width, height)
    if geo is None:
        return None
    label = expected_label(geo)
    arm = ARMS.classify(pose, width, height)
    raised = POSTURE.raised_limbs(pose, width, height)
    where = 'frame %d (wrists up %.2f/%.2f, out %.2f/%.2f torso)' % ((index,) + geo)
    if label == 'up':
        assert arm == 'ALL_HANDS_UP', where + ': arm pose %r' % arm
        assert {'left_arm', 'right_arm'} <= raised, where + ': raised %r' % raised
    elif label == 'down':
        assert arm == 'NORMAL', where + ': arm pose %r' % arm
        assert not raised & {'left_arm', 'right_arm'}, where + ': raised %r' % raised
    else:
        assert not (arm == 'NORMAL' and max(geo[:2]) > 0.25), where + ': NORMAL with a wrist up'
        assert not (arm == 'ALL_HANDS_UP' and min(geo[:2]) < -0.25), where + ': ALL_HANDS_UP with a wrist down'
        assert arm not in ('LEFT_UP', 'RIGHT_UP'), where + ': one-arm pose %r' % arm
    # Nobody lifts a knee in these videos.
    assert not raised & {'left_leg', 'right_leg'}, where + ': raised %r' % raised
    return label


def check_video(path, min_up, min_down, together_frames=None):
    """Checks every frame; the held posture only over the first ``together_frames`` frames
    (all of them by default), where both arms move together."""
    frames = video(path)
    labels = [check_frame(i, *f) for i, f in enumerate(frames)]
    assert labels.count('up') >= min_up and labels.count('down') >= min_down, labels
    # Both arms go up and down together, so the held (debounced) posture never turns.
    held = HeldGesture(3)
    actions = [held.update(POSTURE.action(*f) if f[0] is not None else '') for f in frames[:together_frames]]
    assert set(actions) == {''}, [(i, a) for i, a in enumerate(actions) if a]
    return labels


def test_jumping_jacks_every_frame_matches_arm_geometry():
    labels = check_video(shared('video/jumping_jacks_3s__sports2d_crop.mp4'), min_up=15, min_down=15)
    assert len(labels) == 90


def test_arms_up_down_video_every_frame_matches_arm_geometry():
    labels = check_video(shared('video/arms_up_down_4s__tfjs_pose_1.mp4'), min_up=15, min_down=8)
    assert len(labels) == 120


def test_registry_jumping_jacks_match_arm_geometry():
    # Sports2D's demo: jumping jacks up to about frame 100, then the person turns and
    # walks off (shoulder and hip visibility falls below 0.7 from frame 103).
    labels = check_video(registry('sports2d_demo.mp4'), min_up=15, min_down=20, together_frames=100)
    assert labels[:100].count(None) < 15  # the first frames find nobody or a faint pose


def photos(kind):
    paths = sorted(glob.glob(os.path.join(shared('body'), kind + '__*')))
    assert paths, 'no %s photos' % kind
    return paths


def test_arms_up_photos():
    for path in photos('arms_up'):
        pose, w, h = photo(path)
        assert ARMS.classify(pose, w, h) == 'ALL_HANDS_UP', path
        assert {'left_arm', 'right_arm'} <= POSTURE.raised_limbs(pose, w, h), path
        states = WRISTS.states(pose, w, h)
        assert [s.vertical for s in states] == ['Up', 'Up'], (path, states)


def test_arms_down_photos():
    for path in photos('arms_down'):
        pose, w, h = photo(path)
        assert ARMS.classify(pose, w, h) == 'NORMAL', path
        assert POSTURE.raised_limbs(pose, w, h) == set(), path
        assert POSTURE.action(pose, w, h) == ''
        assert rc_command(WRISTS.states(pose, w, h)) == '0,0', path


def test_arms_out_photos():
    for path in photos('arms_out'):
        pose, w, h = photo(path)
        # No arm-manual pose has the arms level; both arms count as raised for posture
        # (so no single turn), and both wrists are Out for the rc car.
        assert ARMS.classify(pose, w, h) == '', path
        assert {'left_arm', 'right_arm'} <= POSTURE.raised_limbs(pose, w, h), path
        assert POSTURE.action(pose, w, h) == '', path
        states = WRISTS.states(pose, w, h)
        assert [s.horizontal for s in states] == ['Out', 'Out'], (path, states)


def test_one_arm_photo_is_not_both_arms_up():
    pose, w, h = photo(shared('body/one_arm_up_wave__tfjs.jpg'))
    assert ARMS.classify(pose, w, h) != 'ALL_HANDS_UP'


def test_registry_astronaut_hands_out_of_view_gives_no_pose_or_command():
    pose, w, h = photo(registry('astronaut.png'))
    assert pose is not None
    assert ARMS.classify(pose, w, h) == ''  # wrists not visible: no pose is guessed
    assert rc_command(WRISTS.states(pose, w, h)) == ''


@pytest.mark.parametrize('kind', ['arms_up', 'arms_down'])
def test_rotated_photo_keeps_its_arm_pose(kind):
    # The arm angles are measured against the shoulder line, so they do not depend on
    # the camera's roll.
    import cv2
    for path in photos(kind):
        a = ARMS.classify(*photo(path))
        b = ARMS.classify(*photo(path, cv2.ROTATE_90_CLOCKWISE))
        assert a == b, path
