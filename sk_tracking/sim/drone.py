"""A simulated drone: landed or flying, a point whose position integrates body velocities."""

import math
from typing import List, Sequence, Tuple

from sk_tracking.control.drone_commands import FLIP_DIRECTIONS, ZERO_TWIST, DroneConfigError

#: ((vx, vy, vz) m/s, (wx, wy, wz) rad/s), body frame.
Twist = Tuple[Tuple[float, float, float], Tuple[float, float, float]]

LANDED = 'landed'
FLYING = 'flying'


class SimulatedDrone:
    """A point drone: landed or flying, position from integrated body velocities.

    Takeoff lifts it to ``takeoff_height_m``; land and emergency put it down and stop it;
    flips count only in flight; velocities are clamped and act only in flight, and fall
    to zero when no velocity command arrived for ``cmd_timeout_s`` (as the Tello does).

    Args:
        takeoff_height_m: height after takeoff, m (> 0).
        max_linear_mps, max_angular_rps: clamps on commanded velocities.
        cmd_timeout_s: velocity hold time without a new command, s (> 0).
    """

    def __init__(self, takeoff_height_m: float = 1.0, max_linear_mps: float = 1.0, max_angular_rps: float = 1.5,
                 cmd_timeout_s: float = 0.5):
        for name, value in (('takeoff_height_m', takeoff_height_m), ('max_linear_mps', max_linear_mps),
                            ('max_angular_rps', max_angular_rps), ('cmd_timeout_s', cmd_timeout_s)):
            if not float(value) > 0.0:
                raise DroneConfigError('%s must be > 0, got %r' % (name, value))
        self.takeoff_height_m = float(takeoff_height_m)
        self.max_linear_mps = float(max_linear_mps)
        self.max_angular_rps = float(max_angular_rps)
        self.cmd_timeout_s = float(cmd_timeout_s)
        self.state = LANDED
        self.position: List[float] = [0.0, 0.0, 0.0]
        self.yaw = 0.0
        self.velocity: Twist = ZERO_TWIST
        self.flips: List[str] = []
        self.events: List[str] = []
        self._since_cmd_s = 0.0

    def takeoff(self) -> None:
        """Lifts a landed drone to ``takeoff_height_m``."""
        if self.state == LANDED:
            self.state = FLYING
            self.position[2] = self.takeoff_height_m
            self.events.append('takeoff')

    def land(self, reason: str = 'land') -> None:
        """Puts a flying drone down and stops it; ``reason`` is the event recorded."""
        if self.state == FLYING:
            self.state = LANDED
            self.position[2] = 0.0
            self.velocity = ZERO_TWIST
            self.events.append(reason)

    def emergency(self) -> None:
        """Lands at once (recorded as ``emergency``)."""
        self.land('emergency')

    def flip(self, direction: str) -> None:
        """Raises DroneConfigError on a direction outside l, r, f, b."""
        if direction not in FLIP_DIRECTIONS:
            raise DroneConfigError('flip direction must be one of %s, got %r' % (', '.join(FLIP_DIRECTIONS), direction))
        if self.state == FLYING:
            self.flips.append(direction)
            self.events.append('flip ' + direction)

    def command_velocity(self, linear: Sequence[float], angular: Sequence[float]) -> None:
        """Sets body-frame velocities (m/s, rad/s), clamped; ignored while landed."""
        def clamp(v: float, limit: float) -> float:
            return max(-limit, min(limit, float(v)))
        self._since_cmd_s = 0.0
        if self.state != FLYING:
            self.velocity = ZERO_TWIST
            return
        lx, ly, lz = (clamp(v, self.max_linear_mps) for v in linear)
        ax, ay, az = (clamp(v, self.max_angular_rps) for v in angular)
        self.velocity = ((lx, ly, lz), (ax, ay, az))

    def step(self, dt_s: float) -> None:
        """Advances the simulation by ``dt_s`` seconds."""
        self._since_cmd_s += dt_s
        if self._since_cmd_s > self.cmd_timeout_s:
            self.velocity = ZERO_TWIST
        if self.state != FLYING:
            return
        (vx, vy, vz), (_, _, wz) = self.velocity
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        self.position[0] += (c * vx - s * vy) * dt_s
        self.position[1] += (s * vx + c * vy) * dt_s
        self.position[2] = max(0.1, self.position[2] + vz * dt_s)  # never flies into the floor
        self.yaw = math.atan2(math.sin(self.yaw + wz * dt_s), math.cos(self.yaw + wz * dt_s))

    @property
    def moving(self) -> bool:
        """Whether any commanded velocity is non-zero."""
        return any(v != 0.0 for v in self.velocity[0] + self.velocity[1])
