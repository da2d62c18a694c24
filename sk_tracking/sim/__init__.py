"""The simulated devices: a headless PyBullet world standing in for Gazebo (a Husky base and
an xarm6 arm), and the plain-Python drone (:mod:`sk_tracking.sim.drone`) and pan-tilt
(:mod:`sk_tracking.sim.pan_tilt`; their nodes' parameters: :mod:`sk_tracking.sim.device_config`).

Plain Python, no rospy: :class:`~sk_tracking.sim.world.SimWorld` steps the physics;
:class:`~sk_tracking.sim.base.DiffDriveBase` follows (linear, angular) velocity commands
as a differential drive and reports odometry; :class:`~sk_tracking.sim.arm.Arm` follows
joint targets (directly or along a :class:`~sk_tracking.sim.trajectory.JointTrajectory`)
and reports joint states; :class:`~sk_tracking.sim.scene.SimScene` holds the world and
its robots (built again on a reset); :class:`~sk_tracking.sim.clock_follower.ClockFollower`
turns another node's /clock into physics times and says when it started over;
:mod:`sk_tracking.sim.description` makes their URDFs for
robot_state_publisher. The simulator node wires them to ROS topics.

The names below are imported on first use, so ``sk_tracking.sim.description`` and
``sk_tracking.sim.config`` load without PyBullet (whose import prints a banner on
stderr, which would land in every ``roslaunch`` that runs robot_description.py).
"""

import importlib

_WHERE = {'Arm': 'arm', 'ArmError': 'arm', 'JointState': 'arm', 'DiffDriveBase': 'base', 'Odometry': 'base',
          'BaseState': 'base', 'JointTrajectory': 'trajectory', 'JointTrajectoryError': 'trajectory',
          'SimWorld': 'world', 'SimScene': 'scene', 'ClockFollower': 'clock_follower'}

__all__ = sorted(_WHERE)


def __getattr__(name):
    if name not in _WHERE:
        raise AttributeError('module %r has no attribute %r' % (__name__, name))
    return getattr(importlib.import_module('sk_tracking.sim.' + _WHERE[name]), name)
