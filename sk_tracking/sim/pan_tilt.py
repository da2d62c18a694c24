"""A simulated pan-tilt and where a hand appears in its camera (for the simulator node and tests).

Conventions as :mod:`sk_tracking.control.pan_tilt`: pan positive to the left, tilt
positive upwards, radians.
"""

import math
from typing import List, Optional, Sequence, Tuple

from sk_tracking.control.pan_tilt import PanTiltError, check_limits, clamp


class SimulatedPanTilt:
    """Two joints that move towards their targets at a bounded speed, inside their limits.

    Args:
        limits: JointLimits (rad).
        max_speed_rps: joint speed limit, rad/s (> 0).
    """

    def __init__(self, limits: Sequence[float], max_speed_rps: float = 2.0):
        self.limits = check_limits(limits)
        if not max_speed_rps > 0.0:
            raise PanTiltError('max_speed_rps must be > 0, got %r' % (max_speed_rps,))
        self.max_speed_rps = float(max_speed_rps)
        self.position: List[float] = [0.0, 0.0]
        self.target: List[float] = [0.0, 0.0]

    def command(self, pan: float, tilt: float) -> None:
        """Sets targets, clamped to the limits."""
        lim = self.limits
        self.target = [clamp(pan, lim.pan_min, lim.pan_max), clamp(tilt, lim.tilt_min, lim.tilt_max)]

    def step(self, dt_s: float) -> Tuple[float, float]:
        """Moves each joint towards its target for ``dt_s`` seconds; the new (pan, tilt)."""
        step = self.max_speed_rps * dt_s
        for i in (0, 1):
            self.position[i] += clamp(self.target[i] - self.position[i], -step, step)
        return self.position[0], self.position[1]


class PinholeView:
    """Where a hand at given world angles appears for a camera at given pan/tilt (for tests/sims).

    Args:
        width, height: image size, pixels.
        hfov_rad: horizontal field of view (the vertical one follows from the aspect).
    """

    def __init__(self, width: int = 640, height: int = 480, hfov_rad: float = math.radians(60.0)):
        self.width, self.height = width, height
        self.f_px = (width / 2.0) / math.tan(hfov_rad / 2.0)

    def project(self, hand_azimuth_rad: float, hand_elevation_rad: float, pan: float,
                tilt: float) -> Optional[Tuple[float, float]]:
        """(x, y) pixels of the hand, or None when it is behind or outside the image."""
        a, e = hand_azimuth_rad - pan, hand_elevation_rad - tilt
        if abs(a) >= math.pi / 2 or abs(e) >= math.pi / 2:
            return None
        x = self.width / 2.0 - self.f_px * math.tan(a)  # a hand to the left is at small x
        y = self.height / 2.0 - self.f_px * math.tan(e)
        if not (0 <= x < self.width and 0 <= y < self.height):
            return None
        return x, y
