"""The hand_follower node's parameters: the PID gains (tunable live), joint limits, speed and guard."""

import collections
from typing import Any, Callable, List, Mapping

from sk_tracking.control.pan_tilt import JOINT_NAMES, LIMIT_DEFAULTS, MAX_TUNED_GAIN, JointLimits, PanTiltFollower
from sk_tracking.control.pid import PID
from sk_tracking.control.safety import check_joint_order, joint_limit_parameters, speed_parameter, timing_parameters
from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.core.tuning import Tunable
from sk_tracking.rules.hand import HAND_CHOICES

#: What each gain multiplies: the error is the hand's offset in half-image units.
_GAIN_UNITS = {'kp': 'rad/s per half-image', 'ki': 'rad/s per half-image second', 'kd': 'rad per half-image'}
_GAIN_DEFAULTS = {'kp': 1.5, 'ki': 0.2, 'kd': 0.02}
_GAIN_TERMS = {'kp': 'proportional', 'ki': 'integral', 'kd': 'derivative'}
#: The timing settings a TargetGuard takes (no stop_repeats: it holds targets, it sends no zeros).
TARGET_TIMING = ('timeout_s', 'rate_hz', 'sync_timeout_s')

FollowerConfig = collections.namedtuple('FollowerConfig', ['follower', 'limits', 'max_speed_rps', 'names', 'hand',
                                                           'horizontal_fov_deg', 'timing'])
FollowerConfig.__doc__ = """The hand_follower node's settings.

Attributes:
    follower: the :class:`sk_tracking.control.pan_tilt.PanTiltFollower`.
    limits: its JointLimits (rad).
    max_speed_rps: the joints' speed limit (rad/s), the PIDs' output limit too.
    names: [pan joint, tilt joint].
    hand: 'right_hand', 'left_hand' or 'any'.
    horizontal_fov_deg: the field of view of hand_centre/camera_info.
    timing: the TargetGuard's timing keyword arguments.
"""

#: The hand_follower node's parameters. The six gains can be tuned live (the maximum a
#: tuner offers is :data:`MAX_TUNED_GAIN`, or the start value when that is higher).
HAND_FOLLOWER_PARAMETERS = Declaration.combine('hand_follower.py', [
    Declaration('hand follower', [
        Parameter('%s_%s' % (axis, gain), 'number', _GAIN_DEFAULTS[gain],
                  'the %s axis PID\'s %s gain' % (axis, _GAIN_TERMS[gain]), minimum=0.0, unit=_GAIN_UNITS[gain],
                  tunable=True)
        for axis in ('pan', 'tilt') for gain in ('kp', 'ki', 'kd')
    ] + joint_limit_parameters(LIMIT_DEFAULTS, 'pan_tilt') + [
        speed_parameter('max_speed_rps', 1.5, 'pan_tilt', 'joint_speed_radps', 'the targets move at most this fast',
                        'rad/s'),
        Parameter('pan_home', 'number', 0.0, 'the pan target at start, inside the limits', unit='rad'),
        Parameter('tilt_home', 'number', 0.0, 'the tilt target at start, inside the limits', unit='rad'),
        Parameter('pan_joint', 'text', JOINT_NAMES[0], 'the pan joint in pan_tilt/command'),
        Parameter('tilt_joint', 'text', JOINT_NAMES[1], 'the tilt joint in pan_tilt/command'),
        Parameter('hand', 'text', 'any', 'the hand followed', choices=HAND_CHOICES),
        Parameter('horizontal_fov_deg', 'number', 60.0, 'the field of view of hand_centre/camera_info',
                  minimum=0.0, maximum=180.0, above=True, below=True, unit='deg'),
    ]),
    timing_parameters({'timeout_s': 0.5, 'rate_hz': 30.0}).without(['stop_repeats']),
], 'the hand centre from H_Topic -> PID -> pan_tilt/command joint targets')


def follower_config(lookup: Callable[[str], Any]) -> FollowerConfig:
    """The hand_follower node's settings (:data:`HAND_FOLLOWER_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value, or a lower joint
            limit not below its upper one.
        PanTiltError: a home outside the joint limits.
    """
    v = HAND_FOLLOWER_PARAMETERS.read(lookup)
    speed = v.max_speed_rps
    pids = [PID(v[axis + '_kp'], v[axis + '_ki'], v[axis + '_kd'], -speed, speed) for axis in ('pan', 'tilt')]
    names = [name for name, _ in LIMIT_DEFAULTS]
    check_joint_order(v, names)
    limits = JointLimits(*[v[name] for name in names])
    return FollowerConfig(follower=PanTiltFollower(pids[0], pids[1], limits, (v.pan_home, v.tilt_home)),
                          limits=limits, max_speed_rps=speed, names=[v.pan_joint, v.tilt_joint], hand=v.hand,
                          horizontal_fov_deg=v.horizontal_fov_deg, timing={name: v[name] for name in TARGET_TIMING})


def gain_tunables(gains: Mapping[str, float]) -> List[Tunable]:
    """The six PID gains as dynamic_reconfigure describes them, from their declarations.

    Args:
        gains: ``pan_kp`` ... ``tilt_kd`` -> the gain in force at start
            (:meth:`PanTiltFollower.gains`); each is offered from 0 up to
            :data:`MAX_TUNED_GAIN`, or up to itself when it started higher.
    """
    return HAND_FOLLOWER_PARAMETERS.tunables(gains, maximum={name: max(MAX_TUNED_GAIN, value)
                                                             for name, value in gains.items()})
