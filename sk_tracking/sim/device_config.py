"""The parameters of the simulated device nodes: drone_sim.py and pan_tilt_sim.py.

Devices, so their speeds, height and joint limits have the safety layer's hard bounds
(:data:`sk_tracking.control.safety.DEVICE_LIMITS`) and the drone's ``cmd_timeout_s`` the
watchdog's (:data:`~sk_tracking.control.safety.TIMING_LIMITS`).
"""

import collections
from typing import Any, Callable

from sk_tracking.control.pan_tilt import JOINT_NAMES, LIMIT_DEFAULTS, JointLimits
from sk_tracking.control.safety import TIMING_LIMITS, check_joint_order, joint_limit_parameters, speed_parameter
from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.sim.drone import SimulatedDrone
from sk_tracking.sim.pan_tilt import SimulatedPanTilt

#: The fastest a simulated device steps, Hz.
MAX_STEP_RATE_HZ = 1000.0


DroneSimConfig = collections.namedtuple('DroneSimConfig', ['drone', 'rate_hz', 'odom_frame', 'base_frame'])
DroneSimConfig.__doc__ = """The drone_sim node's settings: a SimulatedDrone, its step rate (Hz) and odometry frames."""

#: The drone_sim node's parameters.
DRONE_SIM_PARAMETERS = Declaration('drone_sim.py', [
    speed_parameter('takeoff_height_m', 1.0, 'drone', 'height_m', 'the height a takeoff lifts it to', 'm'),
    speed_parameter('max_linear_mps', 1.0, 'drone', 'linear_mps', 'commanded linear speeds are clamped to this', 'm/s'),
    speed_parameter('max_angular_rps', 1.5, 'drone', 'angular_radps', 'commanded turn rates are clamped to this',
                    'rad/s'),
    Parameter('cmd_timeout_s', 'number', 0.5, 'no drone/cmd_vel for this long: the drone stops',
              minimum=TIMING_LIMITS['timeout_s'][0], above=True, maximum=TIMING_LIMITS['timeout_s'][1], unit='s'),
    Parameter('rate_hz', 'number', 30.0, 'steps and drone/odom messages a second (wall clock)', minimum=1.0,
              maximum=MAX_STEP_RATE_HZ, unit='Hz'),
    Parameter('odom_frame', 'frame_id', 'drone/odom', 'the frame of drone/odom'),
    Parameter('base_frame', 'frame_id', 'drone/base_link', "the drone's own frame (child_frame_id)"),
], 'a simulated drone: takeoff, land, emergency, flip and drone/cmd_vel in, drone_state and drone/odom out')


def drone_sim_config(lookup: Callable[[str], Any]) -> DroneSimConfig:
    """The drone_sim node's settings (:data:`DRONE_SIM_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value.
    """
    v = DRONE_SIM_PARAMETERS.read(lookup)
    drone = SimulatedDrone(v.takeoff_height_m, v.max_linear_mps, v.max_angular_rps, v.cmd_timeout_s)
    return DroneSimConfig(drone=drone, rate_hz=v.rate_hz, odom_frame=v.odom_frame, base_frame=v.base_frame)


PanTiltSimConfig = collections.namedtuple('PanTiltSimConfig', ['sim', 'names', 'rate_hz'])
PanTiltSimConfig.__doc__ = """The pan_tilt_sim node's settings: a SimulatedPanTilt, its [pan, tilt] joint names
and its step rate (Hz)."""

#: The pan_tilt_sim node's parameters.
PAN_TILT_SIM_PARAMETERS = Declaration('pan_tilt_sim.py', (
    tuple(joint_limit_parameters(LIMIT_DEFAULTS, 'pan_tilt')) + (
        speed_parameter('max_speed_rps', 2.0, 'pan_tilt', 'joint_speed_radps', 'the joints move at most this fast',
                        'rad/s'),
        Parameter('pan_joint', 'text', JOINT_NAMES[0], 'the pan joint in pan_tilt/command and joint_states'),
        Parameter('tilt_joint', 'text', JOINT_NAMES[1], 'the tilt joint in pan_tilt/command and joint_states'),
        Parameter('rate_hz', 'number', 50.0, 'steps and joint_states messages a second (wall clock)', minimum=1.0,
                  maximum=MAX_STEP_RATE_HZ, unit='Hz'),
    )), 'a simulated pan-tilt: pan_tilt/command targets in, joint_states out')


def pan_tilt_sim_config(lookup: Callable[[str], Any]) -> PanTiltSimConfig:
    """The pan_tilt_sim node's settings (:data:`PAN_TILT_SIM_PARAMETERS`).

    Raises:
        ParameterError: naming the first parameter with a bad value, or a lower joint
            limit not below its upper one.
    """
    v = PAN_TILT_SIM_PARAMETERS.read(lookup)
    names = [name for name, _ in LIMIT_DEFAULTS]
    check_joint_order(v, names)
    limits = JointLimits(*[v[name] for name in names])
    return PanTiltSimConfig(sim=SimulatedPanTilt(limits, v.max_speed_rps), names=[v.pan_joint, v.tilt_joint],
                            rate_hz=v.rate_hz)
