"""Whole-body rules on MediaPipe pose landmarks: posture control (arm poses: :mod:`sk_tracking.rules.arm_pose_rules`).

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
