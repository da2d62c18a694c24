"""The user_tracking node's parameters: the gimbal's dead band, speeds, yaw limits and guard."""

import collections
from typing import Any, Callable

from sk_tracking.control.safety import DEFAULT_TIMING, check_joint_order, speed_parameter, timing_parameters
from sk_tracking.control.user_tracker import UserTracker
from sk_tracking.core.declarations import Declaration, Parameter

#: The widest yaw limit, rad: a gimbal turns at most this far either way (the report's 4).
MAX_YAW_RAD = 10.0

#: The user_tracking node's parameters.
USER_TRACKING_PARAMETERS = Declaration.combine('user_tracking.py', [
    Declaration('user tracking', [
        Parameter('epsilon', 'number', 0.1, 'the dead band around the image centre', minimum=0.0, maximum=0.49,
                  unit='image fraction'),
        speed_parameter('yaw_speed', 0.5, 'gimbal', 'angular_radps', 'the yaw speed that centres and sweeps', 'rad/s'),
        speed_parameter('pitch_speed', 0.3, 'gimbal', 'angular_radps', 'the pitch speed that centres', 'rad/s'),
        Parameter('yaw_min', 'number', -4.0, 'the sweep turns back at this yaw', minimum=-MAX_YAW_RAD,
                  maximum=MAX_YAW_RAD, unit='rad'),
        Parameter('yaw_max', 'number', 4.0, 'the sweep turns back at this yaw', minimum=-MAX_YAW_RAD,
                  maximum=MAX_YAW_RAD, unit='rad'),
        Parameter('yaw_joint', 'text', 'gimbal_yaw_joint', 'the yaw joint in joint_states'),
    ]),
    timing_parameters({'timeout_s': 1.0}),
], 'the shoulder midpoint on H_Topic -> gimbal/cmd_speed that keeps the user centred, a sweep when nobody')

UserTrackingConfig = collections.namedtuple('UserTrackingConfig', ['tracker', 'yaw_joint', 'timing'])
UserTrackingConfig.__doc__ = """The user_tracking node's settings: its UserTracker, the yaw joint's name and the
guard's timing keyword arguments."""


def tracking_config(lookup: Callable[[str], Any]) -> UserTrackingConfig:
    """The user_tracking node's settings (:data:`USER_TRACKING_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value, or a yaw_min not below yaw_max.
    """
    v = USER_TRACKING_PARAMETERS.read(lookup)
    check_joint_order(v, ('yaw_min', 'yaw_max'))
    return UserTrackingConfig(tracker=UserTracker(v.epsilon, v.yaw_speed, v.pitch_speed, v.yaw_min, v.yaw_max),
                              yaw_joint=v.yaw_joint, timing={name: v[name] for name in DEFAULT_TIMING})
