"""Whole-body rules on MediaPipe pose landmarks: posture control and arm poses.

Posture control follows the ROS 2 MediaPipe manual's body control: for each limb a ratio
of squared pixel distances (its ``joint_distance``) says whether it is raised, and a
limb counts only once it has been seen raised for several consecutive frames (the
manual's per-limb counters). Arm poses follow the arm manual: the signed angle of each
upper arm against the shoulder line and of each elbow, compared with angle ranges.

Sides are the person's own (pose ``LEFT_*``/``RIGHT_*`` on an unmirrored image, see
:mod:`sk_tracking.perception.landmark_detector`). Turning directions are the robot's own (REP 103):
``LEFT`` turns the robot counter-clockwise.

All functions take pixel points, an (33, 2) array from :func:`pixel_points`, because
both documents measure in pixels and angles depend on the image's aspect ratio.
"""

import collections

import numpy as np

from sk_tracking.core.errors import ConfigurationError
from sk_tracking.perception.landmarks import Pose


class BodyRuleError(ConfigurationError):
    """Bad rule parameters or landmark arrays; the message says which."""


def pixel_points(pose, width, height):
    """Pose landmarks in pixels.

    Args:
        pose: array (33, 4) of normalised x, y, z, visibility (a Detection's ``pose``).
        width, height: image size in pixels (> 0).

    Returns:
        float array (33, 2): x to the right, y downwards, in pixels.

    Raises:
        BodyRuleError: on a wrong shape or a non-positive image size.
    """
    pose = np.asarray(pose, dtype=np.float64)
    if pose.ndim != 2 or pose.shape[0] != len(Pose) or pose.shape[1] < 2:
        raise BodyRuleError('expected pose landmarks of shape (33, 4), got %r' % (pose.shape,))
    if width <= 0 or height <= 0:
        raise BodyRuleError('image size must be positive, got %rx%r' % (width, height))
    return pose[:, :2] * np.array([float(width), float(height)])


def facing_camera(points):
    """True when the person's sides lie as seen from the front: with the head up, the
    left shoulder is on the image's right.

    Measured as the sign of the cross product of the shoulder line (right -> left) and
    the direction from the nose down to the shoulder midpoint, so it holds at any camera
    roll. From behind (or when the tracker swaps the sides for a frame, which MediaPipe
    does during fast arm swings) every signed angle flips and a lowered arm reads as
    raised, so rules that depend on sides give nothing then.
    """
    across = points[Pose.LEFT_SHOULDER] - points[Pose.RIGHT_SHOULDER]
    down = (points[Pose.LEFT_SHOULDER] + points[Pose.RIGHT_SHOULDER]) / 2.0 - points[Pose.NOSE]
    return bool(across[0] * down[1] - across[1] * down[0] > 0)


def _sq(v):
    return float(v[0] ** 2 + v[1] ** 2)


def _ratio(num, den):
    return num / den if den > 0 else float('inf')


def joint_distance_ratios(points):
    """The manual's four limb ratios (squared pixel distances).

    Arms: |hip - shoulder|^2 / |hip - wrist|^2 on each side; below 1 the wrist is further
    from the hip than the shoulder is, i.e. the arm is raised. Legs:
    |hip - ankle|^2 / |ankle - knee|^2; standing it is about 4 (the ankle is two shin
    lengths below the hip), and it drops below 2 when the knee comes up.

    Args:
        points: (33, 2) pixel points.

    Returns:
        dict with keys left_arm, right_arm, left_leg, right_leg (floats, inf when the
        denominator is zero).
    """
    p = points
    return {
        'left_arm': _ratio(_sq(p[Pose.LEFT_HIP] - p[Pose.LEFT_SHOULDER]), _sq(p[Pose.LEFT_HIP] - p[Pose.LEFT_WRIST])),
        'right_arm': _ratio(_sq(p[Pose.RIGHT_HIP] - p[Pose.RIGHT_SHOULDER]),
                            _sq(p[Pose.RIGHT_HIP] - p[Pose.RIGHT_WRIST])),
        'left_leg': _ratio(_sq(p[Pose.LEFT_HIP] - p[Pose.LEFT_ANKLE]), _sq(p[Pose.LEFT_ANKLE] - p[Pose.LEFT_KNEE])),
        'right_leg': _ratio(_sq(p[Pose.RIGHT_HIP] - p[Pose.RIGHT_ANKLE]),
                            _sq(p[Pose.RIGHT_ANKLE] - p[Pose.RIGHT_KNEE])),
    }


#: Which action each raised limb asks for (robot's own turning sense, REP 103).
LIMB_ACTIONS = collections.OrderedDict([
    ('left_arm', 'LEFT'),
    ('right_arm', 'RIGHT'),
    ('left_leg', 'GO'),
    ('right_leg', 'BACK'),
])

#: Landmarks each limb's ratio is made of; all must be visible for the limb to count.
LIMB_LANDMARKS = {
    'left_arm': (Pose.LEFT_HIP, Pose.LEFT_SHOULDER, Pose.LEFT_WRIST),
    'right_arm': (Pose.RIGHT_HIP, Pose.RIGHT_SHOULDER, Pose.RIGHT_WRIST),
    'left_leg': (Pose.LEFT_HIP, Pose.LEFT_KNEE, Pose.LEFT_ANKLE),
    'right_leg': (Pose.RIGHT_HIP, Pose.RIGHT_KNEE, Pose.RIGHT_ANKLE),
}


class PostureRules:
    """Raw (per-frame) posture: which limbs are raised, and the action they ask for.

    Args:
        arm_ratio_max: an arm is raised when its ratio is below this (manual: 1).
        leg_ratio_max: a leg is raised when 0 < its ratio < this (manual: 2).
        min_visibility: every landmark a limb uses must be at least this visible (0..1).

    Raises:
        BodyRuleError: on a threshold out of range.
    """

    def __init__(self, arm_ratio_max=1.0, leg_ratio_max=2.0, min_visibility=0.5):
        if not arm_ratio_max > 0:
            raise BodyRuleError('arm_ratio_max must be > 0, got %r' % arm_ratio_max)
        if not leg_ratio_max > 0:
            raise BodyRuleError('leg_ratio_max must be > 0, got %r' % leg_ratio_max)
        if not 0.0 <= min_visibility <= 1.0:
            raise BodyRuleError('min_visibility must be within [0, 1], got %r' % min_visibility)
        self.arm_ratio_max = float(arm_ratio_max)
        self.leg_ratio_max = float(leg_ratio_max)
        self.min_visibility = float(min_visibility)

    def raised_limbs(self, pose, width, height):
        """Limbs raised in one frame.

        Args:
            pose: (33, 4) normalised landmarks, or None when nobody is seen.
            width, height: image size in pixels.

        Returns:
            set of limb names (keys of :data:`LIMB_ACTIONS`).
        """
        if pose is None:
            return set()
        pose = np.asarray(pose, dtype=np.float64)
        ratios = joint_distance_ratios(pixel_points(pose, width, height))
        raised = set()
        for limb, value in ratios.items():
            if min(pose[i, 3] for i in LIMB_LANDMARKS[limb]) < self.min_visibility:
                continue
            if limb.endswith('arm'):
                if value < self.arm_ratio_max:
                    raised.add(limb)
            elif 0.0 < value < self.leg_ratio_max:
                raised.add(limb)
        return raised

    def action(self, pose, width, height):
        """The action of one frame: "" unless exactly one limb is raised.

        Two raised limbs (both arms up, a jumping jack) ask for contradictory motions,
        so they ask for nothing rather than for whichever is checked first.
        """
        raised = self.raised_limbs(pose, width, height)
        if len(raised) != 1:
            return ''
        return LIMB_ACTIONS[raised.pop()]


class HeldGesture:
    """Debounce: a value counts only after it has been seen in ``frames`` consecutive frames.

    Args:
        frames: consecutive frames required (>= 1). The manual counted limbs over a few
            frames before it moved; 1 passes every value through.

    Raises:
        BodyRuleError: when frames < 1.
    """

    def __init__(self, frames=3):
        if int(frames) != frames or frames < 1:
            raise BodyRuleError('frames must be an integer >= 1, got %r' % frames)
        self.frames = int(frames)
        self._candidate = ''
        self._count = 0
        self.value = ''

    def update(self, value):
        """Feeds one frame's raw value; returns the held value ("" until one is held)."""
        if value == self._candidate:
            self._count += 1
        else:
            self._candidate, self._count = value, 1
        if self._candidate == '' or self._count >= self.frames:
            self.value = self._candidate
        return self.value

    def reset(self):
        """Forgets everything (the person left)."""
        self._candidate, self._count, self.value = '', 0, ''


# ---------------------------------------------------------------- arm poses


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
