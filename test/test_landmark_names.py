"""Our landmark enums agree with MediaPipe's own numbering."""

import mediapipe as mp

from sk_tracking.perception.landmarks import FINGERS, Hand, Pose


def test_hand_names_match_mediapipe():
    theirs = {lm.name: lm.value for lm in mp.solutions.hands.HandLandmark}
    assert {lm.name: lm.value for lm in Hand} == theirs


def test_pose_names_match_mediapipe():
    theirs = {lm.name: lm.value for lm in mp.solutions.pose.PoseLandmark}
    assert {lm.name: lm.value for lm in Pose} == theirs


def test_each_finger_ends_at_its_tip():
    for name, joints in FINGERS.items():
        assert joints[-1].name.endswith('TIP'), name
        assert list(joints) == sorted(joints)
