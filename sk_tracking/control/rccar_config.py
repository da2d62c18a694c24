"""The rc-car nodes' parameters: rccar_command.py (arms -> commands) and rccar_movement.py
(commands -> a Twist through the guard)."""

import collections
from typing import Any, Callable

from sk_tracking.control.rccar import CommandAverager, WristStates
from sk_tracking.control.safety import DEFAULT_TIMING, device_maximum, speed_parameter, timing_parameters
from sk_tracking.core.declarations import Declaration, Parameter

#: The topic of the report's "direction,movement" strings (global, as the report has it).
COMMAND_TOPIC = Parameter('command_topic', 'topic', '/cmd_command',
                          'the "direction,movement" strings (std_msgs/String)')

#: The rccar_command node's parameters.
RCCAR_COMMAND_PARAMETERS = Declaration('rccar_command.py', [
    Parameter('out_threshold', 'number', 1.0, 'a wrist further out than this from its shoulder is Out',
              minimum=0.0, unit='shoulder widths'),
    Parameter('vertical_threshold', 'number', 0.25, 'a wrist further above / below its shoulder is Up / Down',
              minimum=0.0, unit='shoulder widths'),
    Parameter('min_visibility', 'number', 0.5, 'shoulders and wrists must be at least this visible',
              minimum=0.0, maximum=1.0),
    COMMAND_TOPIC,
], 'wrists against shoulders on H_Topic -> "direction,movement" on command_topic')

RcCarCommandConfig = collections.namedtuple('RcCarCommandConfig', ['states', 'topic'])
RcCarCommandConfig.__doc__ = """The rccar_command node's settings: its WristStates and the topic it publishes on."""


def rccar_command_config(lookup: Callable[[str], Any]) -> RcCarCommandConfig:
    """The rccar_command node's settings (:data:`RCCAR_COMMAND_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value.
    """
    v = RCCAR_COMMAND_PARAMETERS.read(lookup)
    return RcCarCommandConfig(states=WristStates(v.out_threshold, v.vertical_threshold, v.min_visibility),
                              topic=v.command_topic)


#: The longest averaging window, s: the report's is 0.5 s; past 2 s a stop waits too long.
MAX_PERIOD_S = 2.0

#: The rccar_movement node's parameters.
RCCAR_MOVEMENT_PARAMETERS = Declaration.combine('rccar_movement.py', [
    Declaration('rccar movement', [
        speed_parameter('velocity_speed', 0.3, 'rccar', 'linear_mps', 'the linear speed of a mean movement of 1',
                        'm/s'),
        speed_parameter('direction_speed', 0.8, 'rccar', 'angular_radps',
                        'the turn rate (positive left) of a mean direction of 1', 'rad/s'),
        Parameter('period_s', 'number', 0.5, 'the averaging window', minimum=0.0, above=True, maximum=MAX_PERIOD_S,
                  unit='s'),
        COMMAND_TOPIC,
    ]),
    timing_parameters({'timeout_s': 1.0}),
], 'command_topic averaged every period_s -> Twist on rccar/cmd_vel')

RcCarMovementConfig = collections.namedtuple('RcCarMovementConfig', ['averager', 'limits', 'period_s', 'topic',
                                                                     'timing'])
RcCarMovementConfig.__doc__ = """The rccar_movement node's settings.

Attributes:
    averager: the :class:`sk_tracking.control.rccar.CommandAverager`.
    limits: the VelocityGuard's (linear m/s, angular rad/s) limits: an rc-car's hard maxima.
    period_s: the averaging window (s).
    topic: the commands' topic.
    timing: the guard's timing keyword arguments.
"""


def rccar_movement_config(lookup: Callable[[str], Any]) -> RcCarMovementConfig:
    """The rccar_movement node's settings (:data:`RCCAR_MOVEMENT_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value.
    """
    v = RCCAR_MOVEMENT_PARAMETERS.read(lookup)
    return RcCarMovementConfig(
        averager=CommandAverager(v.velocity_speed, v.direction_speed),
        limits=(device_maximum('rccar', 'linear_mps'), device_maximum('rccar', 'angular_radps')),
        period_s=v.period_s, topic=v.command_topic, timing={name: v[name] for name in DEFAULT_TIMING})
