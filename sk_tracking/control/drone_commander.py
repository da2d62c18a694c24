"""The debounce of drone commands: one gesture per frame in, what the drone gets out.

One-shot commands (empty, string) fire once per held gesture: the gesture has to end
before the same command can fire again. Movement publishes while its gesture holds and
is zero otherwise: no hand, low confidence, an unmapped gesture, and (in the node) a
timeout or shutdown.
"""

import collections
from typing import Optional

from sk_tracking.control.drone_commands import ZERO_TWIST, DroneConfig

DroneOutput = collections.namedtuple('DroneOutput', ['fire', 'twist', 'action'])
DroneOutput.__doc__ = """What one frame asks of the drone.

Attributes:
    fire: list of one-shot DroneCommands to send now (at most one).
    twist: ((vx, vy, vz), (wx, wy, wz)) to publish on cmd_vel now.
    action: the action the frame's gesture maps to ("" for none).
"""


class DroneCommander:
    """Turns one gesture per frame into drone commands (debounce, one-shot, zero on loss).

    Args:
        config: :class:`sk_tracking.control.drone_commands.DroneConfig`.
    """

    def __init__(self, config: DroneConfig):
        self.config = config
        self._held: Optional[str] = None
        self._count = 0
        self._fired = False

    def reset(self) -> None:
        """Forgets the held gesture (no hand, timeout)."""
        self._held, self._count, self._fired = None, 0, False

    def update(self, gesture: str, probability: float = 1.0, hand_present: bool = True) -> DroneOutput:
        """Feeds one frame.

        Args:
            gesture: the interpreter's gesture name ("" or "none" when nothing).
            probability: its confidence in [0, 1] (rules give 1.0).
            hand_present: False when the frame has no hand: zero motion, streak reset.

        Returns:
            :class:`DroneOutput`.
        """
        if not hand_present:
            self.reset()
            return DroneOutput([], ZERO_TWIST, '')
        action = self.config.action_map.lookup(gesture, probability)
        if action != self._held:
            self._held, self._count, self._fired = action, 0, False
        self._count += 1
        command = self.config.commands.get(action)
        if command is None or self._count < command.hold_frames:
            return DroneOutput([], ZERO_TWIST, action)
        if command.type == 'twist':
            return DroneOutput([], command.twist, action)
        if self._fired:
            return DroneOutput([], ZERO_TWIST, action)
        self._fired = True
        return DroneOutput([command], ZERO_TWIST, action)
