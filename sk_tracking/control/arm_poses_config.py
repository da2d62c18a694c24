"""The arm_poses node's parameters: its YAML of poses, the hold time, the rules and the joint speed."""

import collections
import math
from typing import Any, Callable

from sk_tracking.control.safety import device_maximum, speed_parameter
from sk_tracking.core.declarations import REQUIRED, Declaration, Parameter
from sk_tracking.core.params import ParameterError
from sk_tracking.rules.arm_poses import load_arm_config
from sk_tracking.rules.arm_pose_rules import ArmPoseRules

#: The longest hold of a pose before the arm goes back to reset, s.
MAX_HOLD_S = 600.0

#: The arm_poses node's parameters.
ARM_POSES_PARAMETERS = Declaration('arm_poses.py', [
    Parameter('config', 'text', REQUIRED, 'the arm poses YAML (config/arm_poses.yaml: joints, poses in degrees)'),
    Parameter('hold_s', 'number', 0.0, "a pose's target holds this long, then back to reset (0: the YAML's hold_s)",
              minimum=0.0, maximum=MAX_HOLD_S, unit='s'),
    Parameter('min_visibility', 'number', 0.5, 'shoulders, elbows and wrists must be at least this visible',
              minimum=0.0, maximum=1.0),
    speed_parameter('max_joint_speed_radps', 1.5, 'arm', 'joint_speed_radps',
                    "no joint moves faster: a trajectory's move_s is stretched", 'rad/s'),
], 'arm poses on H_Topic -> JointTrajectory targets on arm/command')

ArmPosesConfig = collections.namedtuple('ArmPosesConfig', ['arm', 'rules', 'max_joint_speed_radps', 'reach_rad'])
ArmPosesConfig.__doc__ = """The arm_poses node's settings.

Attributes:
    arm: the :class:`sk_tracking.rules.arm_poses.ArmConfig` of its YAML (hold_s as the node runs it).
    rules: its :class:`sk_tracking.rules.body.ArmPoseRules`.
    max_joint_speed_radps: the TargetGuard's joint speed limit (rad/s).
    reach_rad: an arm's hard joint limit (rad), each way.
"""


def arm_config(lookup: Callable[[str], Any]) -> ArmPosesConfig:
    """The arm_poses node's settings (:data:`ARM_POSES_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value, or ``config`` when a
            pose has a joint beyond an arm's hard limit.
        ArmConfigError: the YAML cannot be used (naming the file).
    """
    v = ARM_POSES_PARAMETERS.read(lookup)
    config = load_arm_config(v.config)
    if v.hold_s > 0:  # overrides the YAML's hold_s
        config = config._replace(hold_s=v.hold_s)
    reach = device_maximum('arm', 'joint_position_rad')
    for name, degrees in [('reset', config.reset_deg)] + sorted(config.poses_deg.items()):
        if any(abs(math.radians(d)) > reach for d in degrees):
            raise ParameterError('parameter config: %s has a joint beyond the arm\'s hard limit of %g deg'
                                 % (name, math.degrees(reach)))
    return ArmPosesConfig(arm=config, rules=ArmPoseRules(min_visibility=v.min_visibility),
                          max_joint_speed_radps=v.max_joint_speed_radps, reach_rad=reach)
