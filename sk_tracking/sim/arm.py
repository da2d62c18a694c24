"""The xarm6 from pybullet_data following joint targets, with joint states."""

import collections
import math

import pybullet

from sk_tracking.core.errors import DataError
from sk_tracking.sim.trajectory import JointTrajectory, JointTrajectoryError

XARM6_URDF = 'xarm/xarm6_robot.urdf'
#: The xarm6's base link: the root of its robot description (sk_tracking.sim.description).
ARM_ROOT_LINK = 'link_base'

#: One reading of the arm's joints, in URDF order: names, rad, rad/s, N m.
JointState = collections.namedtuple('JointState', ['names', 'positions', 'velocities', 'efforts'])


class ArmError(DataError):
    """A joint command names an unknown joint or a position outside the joint's limits."""


class Arm:
    """A fixed-base arm whose revolute joints follow position targets (PyBullet's PD motors).

    Targets come from :meth:`set_targets` (reach at the joint's velocity limit) or from
    :meth:`follow` (interpolate along a trajectory in simulated time).

    Args:
        world: the SimWorld (the arm registers itself for updates).
        position: (x, y, z) of the arm's base in the world, m.
        urdf: the arm's URDF inside pybullet_data.
    """

    def __init__(self, world, position=(-2.0, 2.0, 0.0), urdf=XARM6_URDF):
        self._client = world.client
        self.body = pybullet.loadURDF(urdf, position, useFixedBase=True, physicsClientId=self._client)
        self._joints, names, self.limits, forces, speeds = [], [], {}, [], []
        self._links = {}
        for j in range(pybullet.getNumJoints(self.body, physicsClientId=self._client)):
            info = pybullet.getJointInfo(self.body, j, physicsClientId=self._client)
            self._links[info[12].decode()] = j
            if info[2] != pybullet.JOINT_REVOLUTE:
                continue
            name = info[1].decode()
            self._joints.append(j)
            names.append(name)
            self.limits[name] = (info[8], info[9])
            forces.append(info[10])
            speeds.append(info[11])
        self.joint_names = tuple(names)
        self._forces, self._speeds = forces, speeds
        self._targets = [0.0] * len(names)
        self._trajectory = None
        self._time_s = 0.0
        world.add(self)

    def _check(self, names, positions):
        unknown = [n for n in names if n not in self.limits]
        if unknown:
            raise ArmError('unknown joint(s) %s; this arm has %s' % (', '.join(unknown), ', '.join(self.joint_names)))
        for name, value in zip(names, positions):
            low, high = self.limits[name]
            if not (math.isfinite(value) and low <= value <= high):
                raise ArmError('joint %s target %r outside its limits [%g, %g] rad' % (name, value, low, high))

    def set_targets(self, targets):
        """Sets position targets (rad) for some joints; the others keep theirs.

        Args:
            targets: dict joint name -> position.

        Raises:
            ArmError: an unknown joint or a position outside its limits; nothing changes.
        """
        self._check(list(targets), [float(v) for v in targets.values()])
        self._trajectory = None
        for name, value in targets.items():
            self._targets[self.joint_names.index(name)] = float(value)

    def follow(self, joint_names, points):
        """Follows a trajectory from now, starting at the joints' current targets.

        Args:
            joint_names: the joints the points refer to (a subset of joint_names).
            points: sequence of (positions, time_from_start_s).

        Raises:
            ArmError: unknown joints or positions outside the limits.
            JointTrajectoryError: a malformed trajectory; nothing changes.
        """
        joint_names = list(joint_names)
        for positions, _ in points:
            if len(positions) != len(joint_names):
                raise JointTrajectoryError('a point has %d positions for %d joints'
                                           % (len(positions), len(joint_names)))
            self._check(joint_names, [float(v) for v in positions])
        self._check(joint_names, [0.0] * len(joint_names))
        start = [self._targets[self.joint_names.index(n)] for n in joint_names]
        self._trajectory = JointTrajectory(joint_names, points, start, self._time_s)

    @property
    def targets(self):
        """dict joint name -> current target position (rad)."""
        return dict(zip(self.joint_names, self._targets))

    def update(self, time_s, dt_s):
        """Sets the joint motors for the next physics step (called by SimWorld.step)."""
        self._time_s = time_s
        if self._trajectory is not None:
            for name, value in zip(self._trajectory.joint_names, self._trajectory.sample(time_s)):
                self._targets[self.joint_names.index(name)] = value
            if time_s - self._trajectory.start_s >= self._trajectory.duration_s:
                self._trajectory = None
        for j, target, force, speed in zip(self._joints, self._targets, self._forces, self._speeds):
            pybullet.setJointMotorControl2(self.body, j, pybullet.POSITION_CONTROL, targetPosition=target,
                                           force=force, maxVelocity=speed, physicsClientId=self._client)

    def link_pose(self, link=ARM_ROOT_LINK):
        """The world pose of one of the arm's URDF links: ((x, y, z) m, quaternion xyzw)."""
        state = pybullet.getLinkState(self.body, self._links[link], computeForwardKinematics=True,
                                      physicsClientId=self._client)
        return tuple(state[4]), tuple(state[5])

    def joint_state(self):
        """The current JointState of the revolute joints."""
        states = pybullet.getJointStates(self.body, self._joints, physicsClientId=self._client)
        return JointState(self.joint_names, tuple(s[0] for s in states), tuple(s[1] for s in states),
                          tuple(s[3] for s in states))
