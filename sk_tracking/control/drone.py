"""Drone steering by hand gestures: commands from YAML, the debounce logic, a simulated drone.

The YAML (``config/drone_gestures.yaml``) has two sections, in the joy_teleop shape of
"commands as data":

- ``mapping``: gesture -> action with its ``min_probability``, read by
  :class:`sk_tracking.core.actions.ActionMap` (the drone report's confidence threshold 0.95);
- ``commands``: action -> what the drone gets. ``type: empty`` (takeoff, land,
  emergency: std_msgs/Empty on ``topic``), ``type: string`` (flip: std_msgs/String
  ``data`` on ``topic``, one of l, r, f, b), ``type: twist`` (movement on ``cmd_vel``,
  ``linear``/``angular`` [x, y, z] in m/s and rad/s). ``hold_frames`` is the number of
  consecutive frames the gesture must be seen before the command acts.

One-shot commands (empty, string) fire once per held gesture: the gesture has to end
before the same command can fire again. Movement publishes while its gesture holds and
is zero otherwise: no hand, low confidence, an unmapped gesture, and (in the node) a
timeout or shutdown.

Nothing here imports rospy.
"""

import collections
import math

from sk_tracking.core.actions import ActionMap, ActionMapError
from sk_tracking.core.config_files import load_yaml
from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.names import topic_name_problem

FLIP_DIRECTIONS = ('l', 'r', 'f', 'b')
COMMAND_TYPES = ('empty', 'string', 'twist')
ZERO_TWIST = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
_COMMAND_KEYS = {
    'empty': ('type', 'topic', 'hold_frames'),
    'string': ('type', 'topic', 'data', 'hold_frames'),
    'twist': ('type', 'linear', 'angular', 'hold_frames'),
}


class DroneConfigError(ConfigurationError):
    """The drone YAML cannot be used; the message names the file and entry."""


DroneCommand = collections.namedtuple('DroneCommand', ['action', 'type', 'topic', 'data', 'twist', 'hold_frames'])
DroneCommand.__doc__ = """One drone command of the YAML.

Attributes:
    action: the action name (TAKEOFF, FLIP_L, ...).
    type: 'empty', 'string' or 'twist'.
    topic: where one-shot commands go ('' for twist, which goes on cmd_vel).
    data: the std_msgs/String payload of 'string' commands ('' otherwise).
    twist: ((vx, vy, vz) m/s, (wx, wy, wz) rad/s) for 'twist', ZERO_TWIST otherwise.
    hold_frames: consecutive frames of the gesture before it acts (>= 1).
"""

DroneOutput = collections.namedtuple('DroneOutput', ['fire', 'twist', 'action'])
DroneOutput.__doc__ = """What one frame asks of the drone.

Attributes:
    fire: list of one-shot DroneCommands to send now (at most one).
    twist: ((vx, vy, vz), (wx, wy, wz)) to publish on cmd_vel now.
    action: the action the frame's gesture maps to ("" for none).
"""


def _vector(where, name, value):
    if value is None:
        return (0.0, 0.0, 0.0)
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise DroneConfigError('%s: %s must be a list [x, y, z], got %r' % (where, name, value))
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise DroneConfigError('%s: %s must hold three finite numbers, got %r' % (where, name, value))
        out.append(float(v))
    return tuple(out)


def _parse_command(origin, action, entry, max_linear_mps, max_angular_rps):
    where = '%s: command %s' % (origin, action)
    if not isinstance(entry, dict):
        raise DroneConfigError('%s must be a dict with a "type", got %r' % (where, entry))
    kind = entry.get('type')
    if kind not in COMMAND_TYPES:
        raise DroneConfigError('%s: type must be one of %s, got %r' % (where, ', '.join(COMMAND_TYPES), kind))
    unknown = sorted(str(k) for k in entry if k not in _COMMAND_KEYS[kind])
    if unknown:
        raise DroneConfigError('%s has unknown key(s) %s; a %s command takes %s'
                               % (where, ', '.join(unknown), kind, ', '.join(_COMMAND_KEYS[kind])))
    hold = entry.get('hold_frames', 1)
    if isinstance(hold, bool) or not isinstance(hold, int) or hold < 1:
        raise DroneConfigError('%s: hold_frames must be an integer >= 1, got %r' % (where, hold))
    topic, data, twist = '', '', ZERO_TWIST
    if kind in ('empty', 'string'):
        topic = entry.get('topic')
        if not isinstance(topic, str) or topic.startswith(('/', '~')) or topic_name_problem(topic):
            raise DroneConfigError('%s: topic must be a relative topic name, got %r' % (where, topic))
    if kind == 'string':
        data = entry.get('data')
        if data not in FLIP_DIRECTIONS:
            raise DroneConfigError('%s: data must be one of %s, got %r' % (where, ', '.join(FLIP_DIRECTIONS), data))
    if kind == 'twist':
        linear = _vector(where, 'linear', entry.get('linear'))
        angular = _vector(where, 'angular', entry.get('angular'))
        if max(abs(v) for v in linear) > max_linear_mps:
            raise DroneConfigError('%s: linear %s exceeds max_linear_mps %g' % (where, list(linear), max_linear_mps))
        if max(abs(v) for v in angular) > max_angular_rps:
            raise DroneConfigError('%s: angular %s exceeds max_angular_rps %g'
                                   % (where, list(angular), max_angular_rps))
        twist = (linear, angular)
    return DroneCommand(action, kind, topic, data, twist, hold)


class DroneConfig:
    """The validated drone YAML: an ActionMap and the action -> DroneCommand table.

    Args:
        action_map: :class:`ActionMap` gesture -> (action, min_probability).
        commands: dict action -> DroneCommand.
    """

    def __init__(self, action_map, commands):
        self.action_map = action_map
        self.commands = dict(commands)

    @classmethod
    def from_dict(cls, data, origin='drone config', max_linear_mps=1.0, max_angular_rps=1.5):
        """Validates a parsed document.

        Raises:
            DroneConfigError: naming the entry at fault: a bad mapping (see ActionMap),
                no ``commands`` dict, a bad command, or an action mapped to a gesture
                without a command (other than NONE, which means "do nothing" on purpose).
        """
        try:
            action_map = ActionMap.from_dict(data, origin)
        except ActionMapError as exc:
            raise DroneConfigError(str(exc)) from None
        commands = data.get('commands')
        if not isinstance(commands, dict) or not commands:
            raise DroneConfigError('%s: expected a "commands:" dict of action -> {type, ...}' % origin)
        parsed = {str(a): _parse_command(origin, str(a), e, max_linear_mps, max_angular_rps)
                  for a, e in commands.items()}
        for gesture in action_map.classes:
            action = action_map.entry(gesture)[0]
            if action != 'NONE' and action not in parsed:
                raise DroneConfigError('%s: gesture %s maps to %s, which has no entry under "commands"'
                                       % (origin, gesture, action))
        return cls(action_map, parsed)

    @classmethod
    def from_yaml(cls, path, **limits):
        """Reads and validates a file (see :meth:`from_dict`)."""
        data = load_yaml(path, DroneConfigError)
        if not isinstance(data, dict):
            raise DroneConfigError('%s: expected a mapping document' % path)
        return cls.from_dict(data, str(path), **limits)

    def topics(self):
        """{topic: type} of the one-shot commands ('empty' or 'string')."""
        return {c.topic: c.type for c in self.commands.values() if c.type != 'twist'}


class DroneCommander:
    """Turns one gesture per frame into drone commands (debounce, one-shot, zero on loss).

    Args:
        config: :class:`DroneConfig`.
    """

    def __init__(self, config):
        self.config = config
        self._held = None
        self._count = 0
        self._fired = False

    def reset(self):
        """Forgets the held gesture (no hand, timeout)."""
        self._held, self._count, self._fired = None, 0, False

    def update(self, gesture, probability=1.0, hand_present=True):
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

    def __init__(self, takeoff_height_m=1.0, max_linear_mps=1.0, max_angular_rps=1.5, cmd_timeout_s=0.5):
        for name, value in (('takeoff_height_m', takeoff_height_m), ('max_linear_mps', max_linear_mps),
                            ('max_angular_rps', max_angular_rps), ('cmd_timeout_s', cmd_timeout_s)):
            if not float(value) > 0.0:
                raise DroneConfigError('%s must be > 0, got %r' % (name, value))
        self.takeoff_height_m = float(takeoff_height_m)
        self.max_linear_mps = float(max_linear_mps)
        self.max_angular_rps = float(max_angular_rps)
        self.cmd_timeout_s = float(cmd_timeout_s)
        self.state = LANDED
        self.position = [0.0, 0.0, 0.0]
        self.yaw = 0.0
        self.velocity = ZERO_TWIST
        self.flips = []
        self.events = []
        self._since_cmd_s = 0.0

    def takeoff(self):
        if self.state == LANDED:
            self.state = FLYING
            self.position[2] = self.takeoff_height_m
            self.events.append('takeoff')

    def land(self, reason='land'):
        if self.state == FLYING:
            self.state = LANDED
            self.position[2] = 0.0
            self.velocity = ZERO_TWIST
            self.events.append(reason)

    def emergency(self):
        self.land('emergency')

    def flip(self, direction):
        """Raises DroneConfigError on a direction outside l, r, f, b."""
        if direction not in FLIP_DIRECTIONS:
            raise DroneConfigError('flip direction must be one of %s, got %r' % (', '.join(FLIP_DIRECTIONS), direction))
        if self.state == FLYING:
            self.flips.append(direction)
            self.events.append('flip ' + direction)

    def command_velocity(self, linear, angular):
        """Sets body-frame velocities (m/s, rad/s), clamped; ignored while landed."""
        def clamp(v, limit):
            return max(-limit, min(limit, float(v)))
        self._since_cmd_s = 0.0
        if self.state != FLYING:
            self.velocity = ZERO_TWIST
            return
        self.velocity = (tuple(clamp(v, self.max_linear_mps) for v in linear),
                         tuple(clamp(v, self.max_angular_rps) for v in angular))

    def step(self, dt_s):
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
    def moving(self):
        return any(v != 0.0 for v in self.velocity[0] + self.velocity[1])


class RulesInterpreter:
    """Gesture of one hand by the drone rule set (:class:`hand_rules.ExtensionRules`).

    Args:
        rules: an ExtensionRules (default margins when None).
    """

    name = 'rules'

    def __init__(self, rules=None):
        from sk_tracking.rules.hand import ExtensionRules
        self.rules = rules or ExtensionRules()

    def interpret(self, hand, width, height, side='right_hand'):
        """(gesture, probability) of a (21, 4) normalised hand in a width x height image."""
        del side  # the hand frame makes the rules side-independent
        result = self.rules.classify(hand, width, height)
        return result.gesture, result.confidence


#: The trainer algorithm (``sk_tracking.learning.algorithms.ALGORITHMS``) of the learned interpreter:
#: scikit-learn's MLPClassifier, standing in for the drone report's 1-D CNN.
MLP_ALGORITHM = 'mlp'


def as_right_hand(hand, side):
    """A left hand mirrored (x -> 1 - x) so that a one-hand model sees every hand as a right one."""
    import numpy as np
    arr = np.array(hand, dtype=np.float64, copy=True)
    if side == 'left_hand':
        arr[:, 0] = 1.0 - arr[:, 0]
    return arr


class LearnedInterpreter:
    """Gesture of one hand by a trained one-hand bundle (``sk_tracking.learning.bundle``).

    The bundle's layout must be one hand part (right_hand); left hands are mirrored.

    Args:
        bundle: a loaded :class:`sk_tracking.learning.bundle.Bundle`.

    Raises:
        DroneConfigError: if the bundle's layout is not a single hand.
    """

    name = 'learned'

    def __init__(self, bundle):
        if tuple(bundle.layout.parts) != ('right_hand',):
            raise DroneConfigError('model %s reads %s; the drone needs a one-hand (right_hand) model'
                                   % (bundle.name or '(unsaved)', bundle.layout.describe()))
        self.bundle = bundle

    @classmethod
    def load(cls, model, data_dir):
        """Loads bundle ``model`` from ``data_dir`` (~ expanded).

        Raises:
            DroneConfigError: naming the ``model`` parameter when it is empty or unloadable.
        """
        import os

        from sk_tracking.learning import bundle as bundles
        if not model:
            raise DroneConfigError('parameter model must name a trained bundle when interpreter is learned')
        try:
            return cls(bundles.load(model, os.path.expanduser(data_dir)))
        except bundles.BundleError as exc:
            raise DroneConfigError('parameter model: %s' % exc) from None

    def interpret(self, hand, width, height, side='right_hand'):
        """(gesture, probability) of a (21, 4) normalised hand (image size unused)."""
        del width, height
        row = as_right_hand(hand, side).reshape(1, -1)
        proba = self.bundle.model.predict_proba(row)[0]
        best = int(proba.argmax())
        return str(self.bundle.model.classes_[best]), float(proba[best])
