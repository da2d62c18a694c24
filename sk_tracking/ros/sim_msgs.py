"""The simulator's ground truth as ROS messages: nav_msgs/Odometry, TF transforms, joint states."""

from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import JointState

from sk_tracking.sim.base import POSE_COVARIANCE, TWIST_COVARIANCE


def odometry_msg(state, stamp, odom_frame, base_frame):
    """nav_msgs/Odometry of a :class:`sk_tracking.sim.base.BaseState`.

    The pose is base_frame's in odom_frame, the twist in base_frame (as REP 105 and
    nav_msgs/Odometry define them); the covariances are the base's POSE_COVARIANCE and
    TWIST_COVARIANCE (ground truth: small, not zero).
    """
    msg = Odometry()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, odom_frame, base_frame
    pose, twist = msg.pose.pose, msg.twist.twist
    pose.position.x, pose.position.y, pose.position.z = state.position_m
    q = pose.orientation
    q.x, q.y, q.z, q.w = state.orientation_xyzw
    twist.linear.x, twist.linear.y, twist.linear.z = state.linear_mps
    twist.angular.x, twist.angular.y, twist.angular.z = state.angular_radps
    msg.pose.covariance = list(POSE_COVARIANCE)
    msg.twist.covariance = list(TWIST_COVARIANCE)
    return msg


def transform_msg(position, orientation_xyzw, stamp, parent, child):
    """geometry_msgs/TransformStamped placing ``child`` at (position, orientation) in ``parent``."""
    msg = TransformStamped()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp, parent, child
    t, r = msg.transform.translation, msg.transform.rotation
    t.x, t.y, t.z = position
    r.x, r.y, r.z, r.w = orientation_xyzw
    return msg


def joint_state_msg(states, stamp):
    """One sensor_msgs/JointState of several :class:`sk_tracking.sim.arm.JointState` readings."""
    msg = JointState()
    msg.header.stamp = stamp
    for state in states:
        msg.name.extend(state.names)
        msg.position.extend(state.positions)
        msg.velocity.extend(state.velocities)
        msg.effort.extend(state.efforts)
    return msg
