"""The drone_control node's parameters: its YAML, the interpreter, the speeds and the guard."""

import collections
from typing import Any, Callable

from sk_tracking.control.drone_commands import DroneConfig
from sk_tracking.control.drone_interpreters import INTERPRETERS, LearnedInterpreter, RulesInterpreter
from sk_tracking.control.safety import DEFAULT_TIMING, speed_parameter, timing_parameters
from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.rules.hand import HAND_CHOICES, ExtensionRules

#: sk_tracking.data.project.DEFAULT_DATA_DIR (control does not import data), ~ expanded at load.
DEFAULT_DATA_DIR = '~/.ros/sk_tracking'

DroneControlConfig = collections.namedtuple('DroneControlConfig', ['drone', 'limits', 'hand', 'interpreter', 'timing'])
DroneControlConfig.__doc__ = """The drone_control node's settings.

Attributes:
    drone: the :class:`sk_tracking.control.drone_commands.DroneConfig` of its YAML.
    limits: the VelocityGuard's six speed limits (3 x max_linear_mps, 3 x max_angular_rps).
    hand: 'right_hand', 'left_hand' or 'any'.
    interpreter: a RulesInterpreter or a LearnedInterpreter.
    timing: the guard's timing keyword arguments.
"""

#: The drone_control node's parameters.
DRONE_CONTROL_PARAMETERS = Declaration.combine('drone_control.py', [
    Declaration('drone control', [
        Parameter('config', 'text', '', "gesture -> drone command YAML ('': the package's config/drone_gestures.yaml)"),
        Parameter('hand', 'text', 'any', 'the hand that steers', choices=HAND_CHOICES),
        Parameter('interpreter', 'text', 'rules', 'the drone rule set, or a trained one-hand bundle (model)',
                  choices=INTERPRETERS),
        Parameter('finger_margin', 'number', 0.2, 'rules: a finger is extended beyond its PIP by this much',
                  minimum=0.0, unit='palm lengths'),
        Parameter('thumb_margin', 'number', 0.1, 'rules: the thumb is extended beyond its MCP by this much',
                  minimum=0.0, unit='palm lengths'),
        Parameter('model', 'text', '', 'learned: the bundle name'),
        Parameter('data_dir', 'text', DEFAULT_DATA_DIR, 'learned: the data directory holding the bundle'),
        speed_parameter('max_linear_mps', 1.0, 'drone', 'linear_mps', 'the highest linear speed of a command', 'm/s'),
        speed_parameter('max_angular_rps', 1.5, 'drone', 'angular_radps', 'the highest turn rate of a command',
                        'rad/s'),
    ]),
    timing_parameters(),
], 'hand gestures on H_Topic -> takeoff, land, emergency, flip and drone/cmd_vel')


def drone_control_config(lookup: Callable[[str], Any], default_config: str) -> DroneControlConfig:
    """The drone_control node's settings (:data:`DRONE_CONTROL_PARAMETERS`).

    Args:
        lookup: callable name -> value or MISSING.
        default_config: the drone YAML when ``config`` is empty (the package's own).

    Raises:
        ParameterError: naming the first parameter with a bad value.
        DroneConfigError: the YAML cannot be used, or ``model`` cannot be loaded.
    """
    v = DRONE_CONTROL_PARAMETERS.read(lookup)
    drone = DroneConfig.from_yaml(v.config or default_config, max_linear_mps=v.max_linear_mps,
                                  max_angular_rps=v.max_angular_rps)
    if v.interpreter == 'rules':
        interpreter: Any = RulesInterpreter(ExtensionRules(v.finger_margin, v.thumb_margin))
    else:
        interpreter = LearnedInterpreter.load(v.model, v.data_dir)
    return DroneControlConfig(drone=drone, limits=(v.max_linear_mps,) * 3 + (v.max_angular_rps,) * 3, hand=v.hand,
                              interpreter=interpreter, timing={name: v[name] for name in DEFAULT_TIMING})
