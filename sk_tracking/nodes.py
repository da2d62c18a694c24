"""Every node's parameter declaration, by the program a launch file starts.

The one index of :class:`sk_tracking.core.declarations.Declaration` objects: the docs'
parameter tables are written from it (``tools/parameter_docs.py``) and the tests check
every launch file's ``<param>`` against it (``test/test_declarations.py``). A node's
declaration lives beside its config builder in the library; this module only collects
them.
"""

from sk_tracking.control.arm_poses_config import ARM_POSES_PARAMETERS
from sk_tracking.control.drone_control_config import DRONE_CONTROL_PARAMETERS
from sk_tracking.control.fall_config import FALL_PARAMETERS
from sk_tracking.control.hand_follower_config import HAND_FOLLOWER_PARAMETERS
from sk_tracking.control.mux_config import MUX_PARAMETERS
from sk_tracking.control.planned_path import PLAN_PARAMETERS
from sk_tracking.control.rccar_config import RCCAR_COMMAND_PARAMETERS, RCCAR_MOVEMENT_PARAMETERS
from sk_tracking.control.robot_control_config import ROBOT_CONTROL_PARAMETERS
from sk_tracking.control.user_tracking_config import USER_TRACKING_PARAMETERS
from sk_tracking.core.declarations import Declaration
from sk_tracking.core.param_restore import RESTORE_PARAMETERS
from sk_tracking.data.logger_config import LOGGER_PARAMETERS
from sk_tracking.data.recording_schedule import SCHEDULE_PARAMETERS
from sk_tracking.demo.monitor_config import MONITOR_PARAMETERS
from sk_tracking.learning.detector_parameters import DETECTOR_PARAMETERS
from sk_tracking.learning.trainer_config import TRAINER_PARAMETERS
from sk_tracking.motion.detector_config import MOTION_PARAMETERS
from sk_tracking.people.hri import HRI_PARAMETERS
from sk_tracking.people.operator_config import OPERATOR_PARAMETERS, SHARED_PUBLISHER_PARAMETERS
from sk_tracking.perception.publisher_config import PUBLISHER_PARAMETERS
from sk_tracking.perception.skeleton_config import SKELETON_PARAMETERS
from sk_tracking.perception.video_time import VIDEO_TIME_PARAMETERS
from sk_tracking.rules.fingertip_config import FINGERTIP_PARAMETERS
from sk_tracking.rules.posture_config import POSTURE_PARAMETERS
from sk_tracking.sim.config import SIMULATOR_PARAMETERS
from sk_tracking.sim.device_config import DRONE_SIM_PARAMETERS, PAN_TILT_SIM_PARAMETERS
from sk_tracking.viz.frames import STATIC_FRAME_PARAMETERS
from sk_tracking.viz.trail import TRAIL_PARAMETERS

#: program -> its Declaration, in the order the docs list them.
DECLARATIONS = {
    'holistic_publisher.py': Declaration.combine(
        'holistic_publisher.py', [PUBLISHER_PARAMETERS, SKELETON_PARAMETERS, SCHEDULE_PARAMETERS,
                                  VIDEO_TIME_PARAMETERS],
        'MediaPipe landmarks of every frame on H_Topic, with the skeleton and TF of the person'),
    'bag_recorder.py': Declaration('bag_recorder.py', [],
                                   'records topics into DATA_DIR/PROJECT_DATE.bag; with --video-time inside the '
                                   'lockstep (arguments, no parameters)'),

    # people: the operator publisher
    'operator_publisher.py': Declaration.combine(
        'operator_publisher.py',
        [SHARED_PUBLISHER_PARAMETERS, SKELETON_PARAMETERS, OPERATOR_PARAMETERS, HRI_PARAMETERS,
         VIDEO_TIME_PARAMETERS],
        "the operator's landmarks on H_Topic (the person who claimed control), every tracked body on REP 155 topics"),

    # data and learning: the logger, the trainer, the detector, motion gestures
    'listener.py': LOGGER_PARAMETERS,
    'trainer.py': TRAINER_PARAMETERS,
    'detector.py': DETECTOR_PARAMETERS,
    'motion_detector.py': MOTION_PARAMETERS,

    # robot control, the mux, the simulator, viewers and tools
    'robot_control.py': Declaration.combine('robot_control.py', [ROBOT_CONTROL_PARAMETERS],
                                            ROBOT_CONTROL_PARAMETERS.doc),
    'cmd_vel_mux.py': Declaration.combine('cmd_vel_mux.py', [MUX_PARAMETERS], MUX_PARAMETERS.doc),
    'simulator.py': Declaration.combine('simulator.py', [SIMULATOR_PARAMETERS], SIMULATOR_PARAMETERS.doc),
    'sim_time_restore.py': Declaration.combine('sim_time_restore.py', [RESTORE_PARAMETERS], RESTORE_PARAMETERS.doc),
    'static_frame.py': Declaration.combine('static_frame.py', [STATIC_FRAME_PARAMETERS],
                                           STATIC_FRAME_PARAMETERS.doc),
    'odom_path.py': Declaration.combine('odom_path.py', [TRAIL_PARAMETERS], TRAIL_PARAMETERS.doc),
    'demo_monitor.py': Declaration.combine('demo_monitor.py', [MONITOR_PARAMETERS, PLAN_PARAMETERS],
                                           MONITOR_PARAMETERS.doc),
    # Not nodes: they take command-line arguments and read no parameter.
    'robot_description.py': Declaration('robot_description.py', [],
                                        "prints a robot's URDF for robot_state_publisher (arguments, no parameters)"),
    'dynparam.py': Declaration('dynparam.py', [], "dynamic_reconfigure's dynparam tool (arguments, no parameters)"),

    # the demos: drone, pan-tilt, rc-car, body poses, fingertip
    'drone_control.py': DRONE_CONTROL_PARAMETERS,
    'drone_sim.py': DRONE_SIM_PARAMETERS,
    'hand_follower.py': HAND_FOLLOWER_PARAMETERS,
    'pan_tilt_sim.py': PAN_TILT_SIM_PARAMETERS,
    'rccar_command.py': RCCAR_COMMAND_PARAMETERS,
    'rccar_movement.py': RCCAR_MOVEMENT_PARAMETERS,
    'user_tracking.py': USER_TRACKING_PARAMETERS,
    'posture_control.py': POSTURE_PARAMETERS,
    'fall_detector.py': FALL_PARAMETERS,
    'arm_poses.py': ARM_POSES_PARAMETERS,
    'fingertip_trajectory.py': FINGERTIP_PARAMETERS,
}


def declaration(program):
    """The Declaration of ``program`` (``detector.py``); KeyError for a program without one."""
    return DECLARATIONS[program]
