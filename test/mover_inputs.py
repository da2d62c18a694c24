"""What makes each mover move, and how to read what it sends: the table of the movers'
stop rostest (mover_stops_node.py) and of its input process (mover_feed_node.py).

Each entry: the node's script and arguments, the input topic, type and a message maker
(``make(stamp)``: a frame that makes the node move), the output topic and type, how to read
the output as numbers, and the kind of output: ``velocity`` (stopped = all zero) or
``target`` (stopped = the targets hold still).
"""

import math
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)

from body_synthetic import H, W, figure  # noqa: E402
from test_hand_rules import synthetic_hand  # noqa: E402

#: The movers' timeouts in these tests (short, so each stop is quick to see).
TIMEOUT_S = 0.5
SYNC_TIMEOUT_S = 2.0
TIMING_ARGS = ['_timeout_s:=%g' % TIMEOUT_S, '_sync_timeout_s:=%g' % SYNC_TIMEOUT_S]


def _holistic(parts, landmarks, stamp):
    from sk_tracking.msg import Holistic
    from sk_tracking.perception.layout import Layout
    layout = Layout(parts)
    h_key, present = layout.pack(landmarks)
    msg = Holistic()
    msg.header.stamp = stamp
    msg.header.frame_id = 'camera'
    msg.parts, msg.present, msg.H_Key = list(layout.parts), present, h_key.tolist()
    msg.width, msg.height = W, H
    return msg


def lying_person(stamp):
    """A person lying across the image (fall detection: fallen after two frames)."""
    f = figure()
    lying = f.copy()
    lying[:, 0], lying[:, 1] = f[:, 1] * H / W, f[:, 0] * W / H * 0.5 + 0.2
    return _holistic(('pose',), {'pose': lying}, stamp)


def person_right_of_centre(stamp):
    """A person standing right of the image centre (the gimbal turns right)."""
    return _holistic(('pose',), {'pose': figure(shift=(200, 0))}, stamp)


#: The arm's input cycle (wall seconds): arms down first, then the right arm up. A pose
#: fires once per holding of it, so the person must leave it before it fires again.
ARM_CYCLE_S, ARM_DOWN_S = 3.0, 0.6


def right_arm_up(stamp):
    """A person raising the right arm (arm poses: RIGHT_UP), lowering it once per cycle."""
    down = time.monotonic() % ARM_CYCLE_S < ARM_DOWN_S
    pose = figure() if down else figure(right_wrist=(200, 40), right_elbow=(240, 90))
    return _holistic(('pose',), {'pose': pose}, stamp)


def index_finger_up(stamp):
    """A right hand with only the index extended (the drone rules' 'one': FORWARD)."""
    return _holistic(('right_hand', 'left_hand'), {'right_hand': synthetic_hand([150, 0, 170, 170, 170])}, stamp)


def hand_right_of_centre(stamp):
    """An open hand a little right of the image centre (the pan-tilt follows it slowly)."""
    hand = synthetic_hand([0, 0, 0, 0, 0])
    hand[:, 0] += 0.1
    return _holistic(('right_hand', 'left_hand'), {'right_hand': hand}, stamp)


def go_gesture(stamp):
    from sk_tracking.msg import Gesture
    msg = Gesture(name='GO', action='GO', probability=0.99, source='mover_stops')
    msg.header.stamp = stamp
    return msg


def forward_command(stamp):
    from std_msgs.msg import String
    del stamp
    return String(data='0,1')


def gestures_forward(stamp):
    """A Twist from the gestures input of the mux (robot control's, remapped)."""
    from geometry_msgs.msg import Twist
    del stamp
    msg = Twist()
    msg.linear.x = 0.2
    return msg


def twist_values(msg):
    return (msg.linear.x, msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y, msg.angular.z)


def vector_values(msg):
    return (msg.x, msg.y, msg.z)


def joint_values(msg):
    return tuple(msg.position)


def trajectory_values(msg):
    return tuple(msg.points[0].positions) if msg.points else ()


def _types():
    from geometry_msgs.msg import Twist, Vector3
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String
    from trajectory_msgs.msg import JointTrajectory

    from sk_tracking.msg import Gesture, Holistic
    return locals()


def movers():
    """name -> the mover's entry (see the module docstring)."""
    t = _types()
    arm_config = os.path.join(os.path.dirname(HERE), 'config', 'arm_poses.yaml')
    reset = tuple(math.radians(d) for d in (0.0, 0.0, 0.0, 0.0, 0.0, -45.0))
    return {
        'robot_control': dict(script='robot_control.py', args=['_linear_speed_mps:=0.3', '_cmd_vel_topics:=[cmd_vel]',
                                                               '_sync_timeout_s:=%g' % SYNC_TIMEOUT_S,
                                                               '_timeout_s:=%g' % TIMEOUT_S],
                              input=('gesture', t['Gesture'], go_gesture), output=('cmd_vel', t['Twist'], twist_values),
                              kind='velocity'),
        'fall_detector': dict(script='fall_detector.py', args=list(TIMING_ARGS),
                              input=('H_Topic', t['Holistic'], lying_person),
                              output=('fall/cmd_vel', t['Twist'], twist_values), kind='velocity'),
        'rccar_movement': dict(script='rccar_movement.py', args=TIMING_ARGS + ['_period_s:=0.2'],
                               input=('/cmd_command', t['String'], forward_command),
                               output=('rccar/cmd_vel', t['Twist'], twist_values), kind='velocity'),
        'user_tracking': dict(script='user_tracking.py', args=list(TIMING_ARGS),
                              input=('H_Topic', t['Holistic'], person_right_of_centre),
                              output=('gimbal/cmd_speed', t['Vector3'], vector_values), kind='velocity'),
        'drone_control': dict(script='drone_control.py', args=list(TIMING_ARGS),
                              input=('H_Topic', t['Holistic'], index_finger_up),
                              output=('drone/cmd_vel', t['Twist'], twist_values), kind='velocity'),
        'hand_follower': dict(script='hand_follower.py', args=TIMING_ARGS + ['_pan_kp:=0.5', '_pan_ki:=0.0'],
                              input=('H_Topic', t['Holistic'], hand_right_of_centre),
                              output=('pan_tilt/command', t['JointState'], joint_values), kind='target'),
        'cmd_vel_mux': dict(script='cmd_vel_mux.py', args=[], input=('gestures/cmd_vel', t['Twist'], gestures_forward),
                            output=('cmd_vel', t['Twist'], twist_values), kind='velocity'),
        'arm_poses': dict(script='arm_poses.py', args=['_config:=' + arm_config, '_hold_s:=1.0'],
                          input=('H_Topic', t['Holistic'], right_arm_up),
                          output=('arm/command', t['JointTrajectory'], trajectory_values), kind='arm', rest=reset),
    }


def is_zero(values):
    return bool(values) and all(v == 0.0 for v in values)


def close(a, b, tol=1e-6):
    return len(a) == len(b) and bool(np.all(np.abs(np.subtract(a, b)) <= tol))
