"""Arm poses to joint targets (the arm manual), driven by time instead of sleeps.

The arm manual moved the arm to a pose's target, slept 3 s inside a thread started per
frame, and then sent the reset pose. Here :class:`ArmPoseCommander` is a small state
machine: frames call :meth:`ArmPoseCommander.on_pose`, a timer calls
:meth:`ArmPoseCommander.tick`, and both only compare times, so no callback blocks and
frames keep flowing while the arm holds. A pose fires once per holding of it: after the
arm went back to reset, the person must leave the pose before it fires again.
"""

import collections
import math

from sk_tracking.core.config_files import load_yaml
from sk_tracking.core.errors import ConfigurationError
from sk_tracking.rules.arm_pose_rules import ARM_POSES
from sk_tracking.rules.body import BodyRuleError, HeldGesture


class ArmConfigError(ConfigurationError):
    """The arm pose configuration is malformed; the message names the key."""


ArmConfig = collections.namedtuple('ArmConfig', ['joint_names', 'reset_deg', 'poses_deg', 'hold_s', 'move_s',
                                                 'hold_frames'])
ArmConfig.__doc__ = """Validated arm configuration (angles in degrees, times in seconds)."""


def _angles(value, key, n, limits):
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise ArmConfigError('%s must be a list of %d joint angles in degrees, got %r' % (key, n, value))
    try:
        angles = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ArmConfigError('%s must hold numbers, got %r' % (key, value)) from None
    for i, (a, (lo, hi)) in enumerate(zip(angles, limits)):
        if not lo <= a <= hi:
            raise ArmConfigError('%s: joint %d target %g deg is outside its limits [%g, %g]' % (key, i + 1, a, lo, hi))
    return angles


def parse_arm_config(data):
    """Validates a mapping as in config/arm_poses.yaml.

    Raises:
        ArmConfigError: naming the first bad key.
    """
    if not isinstance(data, dict):
        raise ArmConfigError('arm config must be a mapping')
    names = data.get('joint_names')
    if not isinstance(names, list) or not names or not all(isinstance(n, str) and n for n in names):
        raise ArmConfigError('joint_names must be a non-empty list of joint names')
    if len(set(names)) != len(names):
        raise ArmConfigError('joint_names has repeated names: %r' % names)
    n = len(names)
    limits = data.get('joint_limits_deg', [[-360.0, 360.0]] * n)
    if not isinstance(limits, list) or len(limits) != n:
        raise ArmConfigError('joint_limits_deg must hold one [lo, hi] per joint')
    try:
        limits = [(float(lo), float(hi)) for lo, hi in limits]
    except (TypeError, ValueError):
        raise ArmConfigError('joint_limits_deg must hold [lo, hi] pairs of numbers') from None
    reset = _angles(data.get('reset'), 'reset', n, limits)
    poses = data.get('poses')
    if not isinstance(poses, dict) or not poses:
        raise ArmConfigError('poses must map pose names to joint angles')
    poses_deg = {}
    for name, value in poses.items():
        if name not in ARM_POSES:
            raise ArmConfigError('poses: unknown pose %r (known: %s)' % (name, ', '.join(ARM_POSES)))
        poses_deg[name] = _angles(value, 'poses.%s' % name, n, limits)
    out = {}
    for key, default, minimum in (('hold_s', 3.0, 0.0), ('move_s', 1.5, 0.0)):
        try:
            v = float(data.get(key, default))
        except (TypeError, ValueError):
            raise ArmConfigError('%s must be a number of seconds' % key) from None
        if not v > minimum:
            raise ArmConfigError('%s must be > 0, got %r' % (key, v))
        out[key] = v
    frames = data.get('hold_frames', 3)
    if isinstance(frames, bool) or not isinstance(frames, int) or frames < 1:
        raise ArmConfigError('hold_frames must be an integer >= 1, got %r' % (frames,))
    return ArmConfig(tuple(names), reset, poses_deg, out['hold_s'], out['move_s'], frames)


def load_arm_config(path):
    """Reads and validates an arm pose YAML file.

    Raises:
        ArmConfigError: unreadable file or bad content (names the file).
    """
    data = load_yaml(path, ArmConfigError, 'the arm poses')
    try:
        return parse_arm_config(data)
    except ArmConfigError as exc:
        raise ArmConfigError('%s: %s' % (path, exc)) from None


ArmCommand = collections.namedtuple('ArmCommand', ['pose', 'positions_deg', 'positions_rad'])
ArmCommand.__doc__ = """A target to publish: pose name ('reset' for the rest pose) and its angles."""


def _command(pose, degrees):
    return ArmCommand(pose, tuple(degrees), tuple(math.radians(d) for d in degrees))


class ArmPoseCommander:
    """Decides when the arm goes to a pose and when it goes back to reset.

    States: idle (at reset, waiting for a held pose), holding (at a pose until
    ``hold_s`` passed), rearming (back at reset, waiting for the person to leave the pose).

    Args:
        config: an :class:`ArmConfig`.
    """

    def __init__(self, config):
        self.config = config
        self._held = HeldGesture(config.hold_frames)
        self.state = 'idle'
        self.pose = ''
        self._since_s = None

    def reset_command(self):
        return _command('reset', self.config.reset_deg)

    def on_pose(self, pose_name, now_s):
        """Feeds one frame's pose ("" or NORMAL for none).

        Args:
            pose_name: the frame's pose from ArmPoseRules.
            now_s: the current time in seconds.

        Returns:
            ArmCommand to publish, or None.
        """
        command = self.tick(now_s)
        held = self._held.update(pose_name if pose_name in self.config.poses_deg else '')
        if self.state == 'rearming' and held != self.pose:
            self.state, self.pose = 'idle', ''
        if self.state == 'idle' and held:
            self.state, self.pose, self._since_s = 'holding', held, now_s
            return _command(held, self.config.poses_deg[held])
        return command

    def tick(self, now_s):
        """Called by a timer (and by every frame): the reset once the hold time is over.

        Returns:
            ArmCommand for the reset pose, or None.
        """
        if self.state == 'holding' and now_s < self._since_s:
            self._since_s = now_s  # the clock went back (a replay restarted): the hold starts again
        if self.state == 'holding' and now_s - self._since_s >= self.config.hold_s:
            self.state = 'rearming'
            return self.reset_command()
        return None

    def person_lost(self, now_s):
        """Nobody is seen: forget the debounce; a held pose still resets on time."""
        del now_s
        self._held.reset()


def trajectory_point(command, move_s):
    """(positions_rad, time_from_start_s) for one JointTrajectory point."""
    return list(command.positions_rad), float(move_s)


__all__ = ['ArmConfig', 'ArmConfigError', 'ArmCommand', 'ArmPoseCommander', 'BodyRuleError',
           'load_arm_config', 'parse_arm_config', 'trajectory_point']
