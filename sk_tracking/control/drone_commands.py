"""The drone's commands as data: the YAML of gestures, actions and what the drone gets.

The YAML (``config/drone_gestures.yaml``) has two sections, in the joy_teleop shape of
"commands as data":

- ``mapping``: gesture -> action with its ``min_probability``, read by
  :class:`sk_tracking.core.actions.ActionMap` (the drone report's confidence threshold 0.95);
- ``commands``: action -> what the drone gets. ``type: empty`` (takeoff, land,
  emergency: std_msgs/Empty on ``topic``), ``type: string`` (flip: std_msgs/String
  ``data`` on ``topic``, one of l, r, f, b), ``type: twist`` (movement on ``cmd_vel``,
  ``linear``/``angular`` [x, y, z] in m/s and rad/s). ``hold_frames`` is the number of
  consecutive frames the gesture must be seen before the command acts
  (:mod:`sk_tracking.control.drone_commander` debounces them).

Nothing here imports rospy.
"""

import collections
import math
from typing import Any, Dict, Mapping, Tuple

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


def _vector(where: str, name: str, value: Any) -> Tuple[float, float, float]:
    if value is None:
        return (0.0, 0.0, 0.0)
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise DroneConfigError('%s: %s must be a list [x, y, z], got %r' % (where, name, value))
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise DroneConfigError('%s: %s must hold three finite numbers, got %r' % (where, name, value))
        out.append(float(v))
    return out[0], out[1], out[2]


def _parse_command(origin: str, action: str, entry: Any, max_linear_mps: float,
                   max_angular_rps: float) -> DroneCommand:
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
    topic: Any = ''
    data: Any = ''
    twist = ZERO_TWIST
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

    def __init__(self, action_map: ActionMap, commands: Mapping[str, DroneCommand]):
        self.action_map = action_map
        self.commands = dict(commands)

    @classmethod
    def from_dict(cls, data: Dict[str, Any], origin: str = 'drone config', max_linear_mps: float = 1.0,
                  max_angular_rps: float = 1.5) -> 'DroneConfig':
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
    def from_yaml(cls, path: str, **limits: float) -> 'DroneConfig':
        """Reads and validates a file (see :meth:`from_dict`)."""
        data = load_yaml(path, DroneConfigError)
        if not isinstance(data, dict):
            raise DroneConfigError('%s: expected a mapping document' % path)
        return cls.from_dict(data, str(path), **limits)

    def topics(self) -> Dict[str, str]:
        """{topic: type} of the one-shot commands ('empty' or 'string')."""
        return {c.topic: c.type for c in self.commands.values() if c.type != 'twist'}
