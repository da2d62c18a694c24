"""Arm poses on MediaPipe pose landmarks, as the arm manual defines them.

The signed angle of each upper arm against the shoulder line and of each elbow, compared
with angle ranges (sides the person's own, angles in pixels: see :mod:`sk_tracking.rules.body`).
"""

import collections

import numpy as np

from sk_tracking.perception.landmarks import Pose
from sk_tracking.rules.body import BodyRuleError, facing_camera, pixel_points

def signed_angle_deg(v1, v2):
    """Angle from v1 to v2 in degrees, in (-180, 180], with the arm manual's sign.

    Positive when v2 is clockwise from v1 on screen (pixel y points down), which is what
    makes a lowered left arm +90 and a raised one -90 against the shoulder line.
    """
    v1 = np.asarray(v1, dtype=np.float64)
    v2 = np.asarray(v2, dtype=np.float64)
    n1, n2 = np.hypot(*v1), np.hypot(*v2)
    if n1 == 0 or n2 == 0:
        return float('nan')
    cos = np.clip(np.dot(v1, v2) / (n1 * n2), -1.0, 1.0)
    angle = float(np.degrees(np.arccos(cos)))
    cross = v2[0] * v1[1] - v2[1] * v1[0]
    return -angle if cross < 0 else angle


def arm_angles(points):
    """Shoulder and elbow angles of both arms (degrees, the arm manual's definitions).

    left_arm: from the shoulder line (left shoulder -> right shoulder) to the left upper
    arm, about +90..+120 hanging down and -90..-120 raised; right_arm mirrors it
    (-90.. down, +90.. up). left_elbow / right_elbow: from the upper arm (elbow ->
    shoulder) to the forearm (elbow -> wrist).

    Args:
        points: (33, 2) pixel points.

    Returns:
        dict with keys left_arm, right_arm, left_elbow, right_elbow.
    """
    p = points
    ls, rs = p[Pose.LEFT_SHOULDER], p[Pose.RIGHT_SHOULDER]
    le, re = p[Pose.LEFT_ELBOW], p[Pose.RIGHT_ELBOW]
    lw, rw = p[Pose.LEFT_WRIST], p[Pose.RIGHT_WRIST]
    return {
        'left_arm': signed_angle_deg(rs - ls, le - ls),
        'right_arm': signed_angle_deg(ls - rs, re - rs),
        'left_elbow': signed_angle_deg(ls - le, lw - le),
        'right_elbow': signed_angle_deg(rs - re, rw - re),
    }


#: The arm manual's ranges (open intervals, degrees), checked in this order, with two
#: changes measured on real media. (1) A raised arm counts from 90 to 165 degrees, not the
#: manual's 90 to 120: people raise their arms in a V or with bent elbows (the jumping-jack
#: photo arms_up__sports2d_f54 measures -142/139), which the manual's range misses.
#: TRIANGLE (bent elbows, -85..-55 / 55..85) is checked before the raises, so the wider
#: range does not swallow it. (2) The manual's AKIMBO right elbow reads "-120 < angle < 90",
#: a typo for the mirror of the left elbow's 90..120; -120..-90 is used.
_UP = 165
DEFAULT_ARM_POSE_RANGES = collections.OrderedDict([
    ('NORMAL', {'left_arm': (90, 120), 'right_arm': (-120, -90)}),
    ('TRIANGLE', {'left_arm': (-150, -120), 'right_arm': (120, 150),
                  'left_elbow': (-85, -55), 'right_elbow': (55, 85)}),
    ('AKIMBO', {'left_arm': (130, 150), 'right_arm': (-150, -130),
                'left_elbow': (90, 120), 'right_elbow': (-120, -90)}),
    ('RIGHT_UP', {'left_arm': (90, 120), 'right_arm': (90, _UP)}),
    ('LEFT_UP', {'left_arm': (-_UP, -90), 'right_arm': (-120, -90)}),
    ('ALL_HANDS_UP', {'left_arm': (-_UP, -90), 'right_arm': (90, _UP)}),
])

ARM_POSES = tuple(DEFAULT_ARM_POSE_RANGES)
_ANGLE_NAMES = ('left_arm', 'right_arm', 'left_elbow', 'right_elbow')
_ARM_LANDMARKS = (Pose.LEFT_SHOULDER, Pose.RIGHT_SHOULDER, Pose.LEFT_ELBOW, Pose.RIGHT_ELBOW,
                  Pose.LEFT_WRIST, Pose.RIGHT_WRIST)


def parse_arm_pose_ranges(value):
    """Validates a pose -> {angle name: [lo, hi]} mapping (e.g. from YAML).

    Raises:
        BodyRuleError: naming the pose and angle at fault.
    """
    if not isinstance(value, dict) or not value:
        raise BodyRuleError('arm pose ranges must be a non-empty mapping pose -> {angle: [lo, hi]}')
    ranges = collections.OrderedDict()
    for pose, limits in value.items():
        if not isinstance(limits, dict) or not limits:
            raise BodyRuleError('arm pose %s: expected a mapping angle -> [lo, hi]' % pose)
        checked = {}
        for name, pair in limits.items():
            if name not in _ANGLE_NAMES:
                raise BodyRuleError('arm pose %s: unknown angle %r (use %s)' % (pose, name, ', '.join(_ANGLE_NAMES)))
            try:
                lo, hi = (float(x) for x in pair)
            except (TypeError, ValueError):
                raise BodyRuleError('arm pose %s: %s must be [lo, hi] in degrees, got %r'
                                    % (pose, name, pair)) from None
            if not -180 <= lo < hi <= 180:
                raise BodyRuleError('arm pose %s: %s needs -180 <= lo < hi <= 180, got %r' % (pose, name, pair))
            checked[name] = (lo, hi)
        ranges[str(pose)] = checked
    return ranges


class ArmPoseRules:
    """Classifies the arms into one of the arm manual's poses.

    Args:
        ranges: pose -> {angle name: (lo, hi)} open intervals in degrees, first match wins
            (default: :data:`DEFAULT_ARM_POSE_RANGES`).
        min_visibility: shoulders, elbows and wrists must be at least this visible.

    Raises:
        BodyRuleError: on malformed ranges or visibility.
    """

    def __init__(self, ranges=None, min_visibility=0.5):
        self.ranges = parse_arm_pose_ranges(dict(ranges if ranges is not None else DEFAULT_ARM_POSE_RANGES))
        if not 0.0 <= min_visibility <= 1.0:
            raise BodyRuleError('min_visibility must be within [0, 1], got %r' % min_visibility)
        self.min_visibility = float(min_visibility)

    def classify_angles(self, angles):
        """The first pose whose every range holds the angles, or ""."""
        for pose, limits in self.ranges.items():
            if all(lo < angles[name] < hi for name, (lo, hi) in limits.items()):
                return pose
        return ''

    def classify(self, pose, width, height):
        """The pose name of one frame ("" for none, nobody, or arms not visible)."""
        if pose is None:
            return ''
        pose = np.asarray(pose, dtype=np.float64)
        if min(pose[i, 3] for i in _ARM_LANDMARKS) < self.min_visibility:
            return ''
        points = pixel_points(pose, width, height)
        if not facing_camera(points):
            return ''
        return self.classify_angles(arm_angles(points))
