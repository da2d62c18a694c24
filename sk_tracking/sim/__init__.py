"""A headless PyBullet world standing in for Gazebo: a Husky base and an xarm6 arm.

Plain Python, no rospy: :class:`~sk_tracking.sim.world.SimWorld` steps the physics;
:class:`~sk_tracking.sim.base.DiffDriveBase` follows (linear, angular) velocity commands
as a differential drive and reports odometry; :class:`~sk_tracking.sim.arm.Arm` follows
joint targets (directly or along a :class:`~sk_tracking.sim.trajectory.JointTrajectory`)
and reports joint states. The simulator node wires them to ROS topics.
"""

from sk_tracking.sim.arm import Arm, ArmError, JointState
from sk_tracking.sim.base import DiffDriveBase, Odometry
from sk_tracking.sim.trajectory import JointTrajectory, TrajectoryError
from sk_tracking.sim.world import SimWorld

__all__ = ['Arm', 'ArmError', 'DiffDriveBase', 'JointState', 'JointTrajectory', 'Odometry',
           'SimWorld', 'TrajectoryError']
