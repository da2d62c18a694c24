"""Driving like an rc car with the arms (the Robomaster report).

- :class:`WristStates`: each wrist against its shoulder gives In/Out (sideways) and
  Up/Down (height), only when shoulders and wrists are visible enough.
- :func:`rc_command`: the left arm gives the direction, the right arm the movement
  (1, 0, -1 each), as the report's "direction,movement" string (its 9-command table).
- :class:`CommandAverager`: the movement node's 0.5 s window: the mean of the commands
  received in the window, scaled into (linear x, angular z); zero for an empty window.

The report's gimbal that keeps the user in view is :mod:`sk_tracking.control.user_tracker`.
Sides are the person's own (pose LEFT_*/RIGHT_* on an unmirrored image). Offsets are
measured in shoulder widths so that the thresholds hold at any distance from the camera.
"""

import collections
from typing import Any, List, Optional, Tuple

import numpy as np

from sk_tracking.core.errors import DataError
from sk_tracking.perception.landmarks import Pose
from sk_tracking.rules.body import BodyRuleError, facing_camera

ArmState = collections.namedtuple('ArmState', ['side', 'horizontal', 'vertical'])
ArmState.__doc__ = """One arm: horizontal 'In'/'Out', vertical 'Up'/'Down'/'' (level, within the dead band)."""


class WristStates:
    """Wrist-vs-shoulder states of both arms.

    Args:
        out_threshold: the wrist is Out when it is further than this many shoulder widths
            sideways (away from the body) from its shoulder.
        vertical_threshold: Up / Down when the wrist is more than this many shoulder widths
            above / below its shoulder; level in between.
        min_visibility: shoulders and wrists must all be at least this visible (0..1).

    Raises:
        BodyRuleError: on a threshold out of range.
    """

    def __init__(self, out_threshold: float = 1.0, vertical_threshold: float = 0.25, min_visibility: float = 0.5):
        if not out_threshold >= 0:
            raise BodyRuleError('out_threshold must be >= 0, got %r' % out_threshold)
        if not vertical_threshold >= 0:
            raise BodyRuleError('vertical_threshold must be >= 0, got %r' % vertical_threshold)
        if not 0.0 <= min_visibility <= 1.0:
            raise BodyRuleError('min_visibility must be within [0, 1], got %r' % min_visibility)
        self.out_threshold = float(out_threshold)
        self.vertical_threshold = float(vertical_threshold)
        self.min_visibility = float(min_visibility)

    def states(self, pose: Any, width: float, height: float) -> Optional[Tuple[ArmState, ArmState]]:
        """(left ArmState, right ArmState), or None when nobody or not visible enough.

        Args:
            pose: (33, 4) normalised landmarks or None.
            width, height: image size in pixels.
        """
        if pose is None:
            return None
        pose = np.asarray(pose, dtype=np.float64)
        joints = (Pose.LEFT_SHOULDER, Pose.RIGHT_SHOULDER, Pose.LEFT_WRIST, Pose.RIGHT_WRIST)
        if min(pose[i, 3] for i in joints) < self.min_visibility:
            return None
        p = pose[:, :2] * np.array([float(width), float(height)])
        shoulder_width = float(np.hypot(*(p[Pose.LEFT_SHOULDER] - p[Pose.RIGHT_SHOULDER])))
        if shoulder_width <= 0 or not facing_camera(p):
            return None
        # Facing the camera the person's left side is on the image's right (+x).
        result: List[ArmState] = []
        for side, shoulder, wrist, outward in (('left', Pose.LEFT_SHOULDER, Pose.LEFT_WRIST, 1.0),
                                               ('right', Pose.RIGHT_SHOULDER, Pose.RIGHT_WRIST, -1.0)):
            out = outward * (p[wrist, 0] - p[shoulder, 0]) / shoulder_width
            up = (p[shoulder, 1] - p[wrist, 1]) / shoulder_width
            horizontal = 'Out' if out > self.out_threshold else 'In'
            vertical = 'Up' if up > self.vertical_threshold else ('Down' if up < -self.vertical_threshold else '')
            result.append(ArmState(side, horizontal, vertical))
        return result[0], result[1]


def arm_value(state: ArmState) -> int:
    """1 for Out+Up, -1 for Out+Down, 0 for In or a level arm."""
    if state.horizontal != 'Out':
        return 0
    return {'Up': 1, 'Down': -1}.get(state.vertical, 0)


def rc_command(states: Optional[Tuple[ArmState, ArmState]]) -> str:
    """The "direction,movement" string: left arm direction (1 left, -1 right), right arm
    movement (1 forward, -1 backward); "" when ``states`` is None."""
    if states is None:
        return ''
    left, right = states
    return '%d,%d' % (arm_value(left), arm_value(right))


#: The report's table: command -> (direction, movement) meaning.
COMMAND_TABLE = collections.OrderedDict(
    ('%d,%d' % (d, m), ({1: 'left', 0: 'STOP', -1: 'right'}[d], {1: 'F', 0: 'STOP', -1: 'B'}[m]))
    for d in (1, 0, -1) for m in (1, 0, -1))


class RcCommandFormatError(DataError):
    """A /cmd_command string that is not "direction,movement" with values in {1, 0, -1}."""


def parse_command(text: Any) -> Tuple[int, int]:
    """(direction, movement) ints from "d,m".

    Raises:
        RcCommandFormatError: for anything but two of 1, 0, -1 separated by a comma.
    """
    parts = str(text).split(',')
    if len(parts) != 2:
        raise RcCommandFormatError('expected "direction,movement", got %r' % text)
    try:
        d, m = (int(p.strip()) for p in parts)
    except ValueError:
        raise RcCommandFormatError('expected integers in "direction,movement", got %r' % text) from None
    if d not in (1, 0, -1) or m not in (1, 0, -1):
        raise RcCommandFormatError('direction and movement must be 1, 0 or -1, got %r' % text)
    return d, m


class CommandAverager:
    """Collects commands and, once per window, turns their mean into a velocity.

    Args:
        velocity_speed: linear speed (m/s) for a mean movement of 1.
        direction_speed: angular speed (rad/s, positive turns left) for a mean direction of 1.

    Raises:
        BodyRuleError: on a negative speed.
    """

    def __init__(self, velocity_speed: float = 0.3, direction_speed: float = 0.8):
        if velocity_speed < 0:
            raise BodyRuleError('velocity_speed must be >= 0, got %r' % velocity_speed)
        if direction_speed < 0:
            raise BodyRuleError('direction_speed must be >= 0, got %r' % direction_speed)
        self.velocity_speed = float(velocity_speed)
        self.direction_speed = float(direction_speed)
        self._directions: List[int] = []
        self._movements: List[int] = []

    def add(self, direction: int, movement: int) -> None:
        """One command of the window (each of 1, 0, -1)."""
        self._directions.append(int(direction))
        self._movements.append(int(movement))

    def flush(self) -> Tuple[float, float]:
        """Ends the window: (linear_x_mps, angular_z_radps), (0, 0) when it was empty."""
        if not self._directions or not self._movements:
            return 0.0, 0.0
        speed = float(np.mean(self._movements)) * self.velocity_speed
        turn = float(np.mean(self._directions)) * self.direction_speed
        self._directions, self._movements = [], []
        return speed, turn
