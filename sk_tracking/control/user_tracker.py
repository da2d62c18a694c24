"""A gimbal that keeps the user in view (the Robomaster report's user tracking).

:class:`UserTracker`: gimbal yaw and pitch speeds from the shoulder midpoint against the
image centre; a sweep between the yaw limits when nobody is seen. Sides are the person's
own (pose LEFT_*/RIGHT_* on an unmirrored image).
"""

from typing import Any, Optional, Tuple

import numpy as np

from sk_tracking.perception.landmarks import Pose
from sk_tracking.rules.body import BodyRuleError


class UserTracker:
    """Gimbal speeds that centre the user, or sweep to find them.

    Image convention: x to the right, y downwards, normalised to [0, 1]. Positive yaw
    turns the gimbal left (REP 103), so a user right of centre gives negative yaw;
    positive pitch tilts it up (a user above centre).

    Args:
        epsilon: dead band around the centre (fraction of the image, 0..0.5).
        yaw_speed: gimbal yaw speed (rad/s) used to centre and to sweep.
        pitch_speed: gimbal pitch speed (rad/s).
        yaw_min, yaw_max: yaw limits (rad); the sweep reverses when it reaches one.
        min_visibility: both shoulders must be at least this visible to count as seen.

    Raises:
        BodyRuleError: on a bad parameter.
    """

    def __init__(self, epsilon: float = 0.1, yaw_speed: float = 0.5, pitch_speed: float = 0.3, yaw_min: float = -4.0,
                 yaw_max: float = 4.0, min_visibility: float = 0.5):
        if not 0.0 <= epsilon < 0.5:
            raise BodyRuleError('epsilon must be within [0, 0.5), got %r' % epsilon)
        if not yaw_speed > 0 or not pitch_speed >= 0:
            raise BodyRuleError('yaw_speed must be > 0 and pitch_speed >= 0')
        if not yaw_min < yaw_max:
            raise BodyRuleError('yaw_min must be < yaw_max, got %r and %r' % (yaw_min, yaw_max))
        if not 0.0 <= min_visibility <= 1.0:
            raise BodyRuleError('min_visibility must be within [0, 1], got %r' % min_visibility)
        self.epsilon = float(epsilon)
        self.yaw_speed = float(yaw_speed)
        self.pitch_speed = float(pitch_speed)
        self.yaw_min = float(yaw_min)
        self.yaw_max = float(yaw_max)
        self.min_visibility = float(min_visibility)
        self.sweep_sign = -1.0  # the report starts by turning right
        self.yaw_rad: Optional[float] = None

    def set_yaw(self, yaw_rad: float) -> None:
        """The gimbal's current yaw from joint states (rad)."""
        self.yaw_rad = float(yaw_rad)

    def shoulder_midpoint(self, pose: Any) -> Optional[Tuple[float, float]]:
        """Normalised (x, y) of the shoulder midpoint, or None when not seen."""
        if pose is None:
            return None
        pose = np.asarray(pose, dtype=np.float64)
        if min(pose[Pose.LEFT_SHOULDER, 3], pose[Pose.RIGHT_SHOULDER, 3]) < self.min_visibility:
            return None
        mid = (pose[Pose.LEFT_SHOULDER, :2] + pose[Pose.RIGHT_SHOULDER, :2]) / 2.0
        return float(mid[0]), float(mid[1])

    def position(self, midpoint: Tuple[float, float]) -> Tuple[str, str]:
        """'left'/'right'/'center' horizontally and 'up'/'down'/'center' vertically."""
        x, y = midpoint
        horizontal = 'right' if x > 0.5 + self.epsilon else ('left' if x < 0.5 - self.epsilon else 'center')
        vertical = 'down' if y > 0.5 + self.epsilon else ('up' if y < 0.5 - self.epsilon else 'center')
        return horizontal, vertical

    def command(self, pose: Any) -> Tuple[float, float]:
        """(yaw_radps, pitch_radps) for one frame (pose None: nobody seen, sweep)."""
        midpoint = self.shoulder_midpoint(pose)
        if midpoint is None:
            return self.sweep(), 0.0
        horizontal, vertical = self.position(midpoint)
        yaw = {'right': -self.yaw_speed, 'left': self.yaw_speed}.get(horizontal, 0.0)
        pitch = {'up': self.pitch_speed, 'down': -self.pitch_speed}.get(vertical, 0.0)
        return yaw, pitch

    def sweep(self) -> float:
        """Yaw speed of the search: keep turning, reverse at a limit."""
        if self.yaw_rad is not None:
            if self.yaw_rad <= self.yaw_min:
                self.sweep_sign = 1.0
            elif self.yaw_rad >= self.yaw_max:
                self.sweep_sign = -1.0
        return self.sweep_sign * self.yaw_speed
