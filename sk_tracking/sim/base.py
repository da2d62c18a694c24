"""The Husky from pybullet_data following velocity commands as a differential drive."""

import collections
import math

import pybullet
from simple_pid import PID

from sk_tracking.control.watchdog import Watchdog
from sk_tracking.sim.arm import JointState
from sk_tracking.sim.description import LEFT_WHEELS, RIGHT_WHEELS, WHEEL_JOINTS  # noqa: F401 (re-exported)

#: Pose and velocity of the base in the odometry frame (its start pose): x, y in m,
#: yaw in rad (counter-clockwise), linear_mps forward speed and angular_radps yaw rate
#: in the base frame (REP 103).
Odometry = collections.namedtuple('Odometry', ['x_m', 'y_m', 'yaw_rad', 'linear_mps', 'angular_radps'])

#: The base_link frame's full pose in the odometry frame and its velocity in its own
#: frame (as nav_msgs/Odometry carries them): position_m (x, y, z), orientation_xyzw,
#: linear_mps (x, y, z) and angular_radps (x, y, z).
BaseState = collections.namedtuple('BaseState', ['position_m', 'orientation_xyzw', 'linear_mps', 'angular_radps'])

HUSKY_URDF = 'husky/husky.urdf'
#: The URDF link whose pose the odometry reports (REP 105's base_link).
BASE_LINK = 'base_link'
HUSKY_WHEEL_RADIUS_M = 0.17775  # husky.urdf wheel cylinders
HUSKY_TRACK_M = 0.5708          # husky.urdf: wheels at y = +-0.2854

#: Standard deviations behind the odometry covariances. The odometry is the physics'
#: ground truth, not dead reckoning from wheel encoders: it does not drift, and its only
#: error is the contact model's (a wheel sinks about 1 mm into the plane, the body
#: rocks by a few mrad on its stiff contacts). 1 mm, 1 mrad, 1 mm/s and 1 mrad/s stand
#: for that: small, so a filter trusts it, but not zero, so its covariance can be inverted.
POSITION_STDDEV_M = 0.001
ANGLE_STDDEV_RAD = 0.001
LINEAR_STDDEV_MPS = 0.001
ANGULAR_STDDEV_RADPS = 0.001


def _diagonal(linear, angular):
    values = [linear ** 2] * 3 + [angular ** 2] * 3
    return tuple(values[i] if i == j else 0.0 for i in range(6) for j in range(6))


#: Row-major 6x6 covariances (x, y, z, rotation about x, y, z) of nav_msgs/Odometry's
#: pose and twist, from the standard deviations above.
POSE_COVARIANCE = _diagonal(POSITION_STDDEV_M, ANGLE_STDDEV_RAD)
TWIST_COVARIANCE = _diagonal(LINEAR_STDDEV_MPS, ANGULAR_STDDEV_RADPS)


class DiffDriveBase:
    """A skid-steer Husky driven like a differential drive.

    Wheel speeds come from the command (v -/+ w * track / 2) / r; because four skidding
    wheels turn slower than that, a PI loop (simple-pid) on the measured forward speed
    and yaw rate corrects the wheel commands until the body follows the command.
    The base stops when no command arrived for ``cmd_timeout_s``.

    Turning in place: husky.urdf puts the chassis' centre of mass 8.7 cm behind the
    wheel centre, so (with PyBullet's 1 kg for each massless link) the rear wheels carry
    60 % of the weight. With one friction coefficient on every wheel the rear ones then
    grip harder sideways, and the base turns about a point some 0.2 m behind base_link:
    4 s at 0.5 rad/s moved base_link 0.38 m. ``balance_grip`` (default) gives each wheel
    a lateral friction inversely proportional to its axle's static load (the lighter
    axle keeps the URDF's coefficient), so every wheel has the same grip, the base turns
    about base_link, and the same turn moves it about 1.5 cm. The loads come from the
    model's masses at start-up, not from measured contact forces.

    Args:
        world: the SimWorld (the base registers itself for updates).
        position: (x, y) start position in the world, m.
        yaw_rad: start heading.
        cmd_timeout_s: silence after which the command becomes zero.
        max_linear_mps: |linear| commands are clamped to this.
        max_angular_radps: |angular| commands are clamped to this.
        max_wheel_torque_nm: motor torque limit per wheel.
        clock: callable giving the seconds the command timeout is measured in; default
            the simulated time.
        balance_grip: equalise the wheels' grip (see above); False keeps the URDF's friction.
    """

    def __init__(self, world, position=(0.0, 0.0), yaw_rad=0.0, cmd_timeout_s=0.5,
                 max_linear_mps=1.0, max_angular_radps=2.0, max_wheel_torque_nm=50.0,
                 wheel_radius_m=HUSKY_WHEEL_RADIUS_M, track_m=HUSKY_TRACK_M, clock=None, balance_grip=True):
        self.world = world
        self._client = world.client
        orientation = pybullet.getQuaternionFromEuler((0, 0, yaw_rad))
        self.body = pybullet.loadURDF(HUSKY_URDF, (position[0], position[1], 0.2), orientation,
                                      physicsClientId=self._client)
        joints = {}
        for j in range(pybullet.getNumJoints(self.body, physicsClientId=self._client)):
            info = pybullet.getJointInfo(self.body, j, physicsClientId=self._client)
            joints[info[1].decode()] = j
            if info[12].decode() == BASE_LINK:
                self._base_link = j
        self._left = [joints[name] for name in LEFT_WHEELS]
        self._right = [joints[name] for name in RIGHT_WHEELS]
        self._wheels = [joints[name] for name in WHEEL_JOINTS]
        self.wheel_radius_m = wheel_radius_m
        self.track_m = track_m
        self.max_linear_mps = max_linear_mps
        self.max_angular_radps = max_angular_radps
        self.max_wheel_torque_nm = max_wheel_torque_nm
        self._start = (position[0], position[1], yaw_rad)
        # The odometry frame: the start pose on the ground (z = 0), heading yaw_rad.
        self._world_to_odom = pybullet.invertTransform((position[0], position[1], 0.0), orientation)
        self.wheel_friction = self._balance_grip() if balance_grip else self._friction()
        self._time_s = 0.0
        self.watchdog = Watchdog(cmd_timeout_s, clock or (lambda: self._time_s))
        self._command = (0.0, 0.0)
        self._pid_linear = PID(1.0, 1.0, 0.0, sample_time=None, output_limits=(-max_linear_mps, max_linear_mps))
        self._pid_angular = PID(2.0, 8.0, 0.0, sample_time=None, output_limits=(-3 * max_angular_radps, 3 * max_angular_radps))
        world.add(self)

    def _friction(self):
        """dict wheel joint name -> its lateral friction coefficient."""
        return {name: pybullet.getDynamicsInfo(self.body, j, physicsClientId=self._client)[1]
                for name, j in zip(WHEEL_JOINTS, self._wheels)}

    def _balance_grip(self):
        """Sets each wheel's friction so that friction x static load is the same on all wheels.

        Returns:
            dict wheel joint name -> the lateral friction coefficient set.
        """
        c = self._client
        base_position, base_orientation = pybullet.getBasePositionAndOrientation(self.body, physicsClientId=c)
        to_base = pybullet.invertTransform(base_position, base_orientation)

        def forward_m(world_point):
            return pybullet.multiplyTransforms(to_base[0], to_base[1], world_point, (0, 0, 0, 1))[0][0]

        # Centre of mass along the base's x axis, over every body PyBullet simulates.
        masses = [(pybullet.getDynamicsInfo(self.body, -1, physicsClientId=c)[0], base_position)]
        for j in range(pybullet.getNumJoints(self.body, physicsClientId=c)):
            masses.append((pybullet.getDynamicsInfo(self.body, j, physicsClientId=c)[0],
                           pybullet.getLinkState(self.body, j, computeForwardKinematics=True,
                                                 physicsClientId=c)[0]))
        com_m = sum(m * forward_m(p) for m, p in masses) / sum(m for m, _ in masses)
        wheel_x = {name: forward_m(pybullet.getLinkState(self.body, j, computeForwardKinematics=True,
                                                         physicsClientId=c)[4])
                   for name, j in zip(WHEEL_JOINTS, self._wheels)}
        front_m = max(wheel_x.values())
        rear_m = min(wheel_x.values())
        # A two-axle beam on the ground: each axle's share of the weight.
        front_share = (com_m - rear_m) / (front_m - rear_m)
        shares = {name: front_share if x > (front_m + rear_m) / 2 else 1.0 - front_share
                  for name, x in wheel_x.items()}
        lightest = min(shares.values())
        friction = {}
        for (name, urdf_mu), j in zip(self._friction().items(), self._wheels):
            friction[name] = urdf_mu * lightest / shares[name]
            pybullet.changeDynamics(self.body, j, lateralFriction=friction[name], physicsClientId=c)
        return friction

    def set_twist(self, linear_mps, angular_radps):
        """Commands a forward speed (m/s) and yaw rate (rad/s, positive left); clamped to the limits.

        Values that are not finite numbers are replaced by zero.
        """
        def clean(value, limit):
            value = float(value)
            return max(-limit, min(limit, value)) if math.isfinite(value) else 0.0
        self._command = (clean(linear_mps, self.max_linear_mps), clean(angular_radps, self.max_angular_radps))
        self.watchdog.feed()

    @property
    def command(self):
        """The (linear_mps, angular_radps) being followed, zero once the command timed out."""
        if self.watchdog.expired():
            return (0.0, 0.0)
        return self._command

    def update(self, time_s, dt_s):
        """Sets the wheel motors for the next physics step (called by SimWorld.step)."""
        self._time_s = time_s
        linear, angular = self.command
        if linear == 0.0 and angular == 0.0:
            self._pid_linear.reset()
            self._pid_angular.reset()
            left = right = 0.0
        else:
            state = self.state()
            self._pid_linear.setpoint = linear
            self._pid_angular.setpoint = angular
            v = linear + self._pid_linear(state.linear_mps[0], dt=dt_s)
            w = angular + self._pid_angular(state.angular_radps[2], dt=dt_s)
            left = (v - w * self.track_m / 2) / self.wheel_radius_m
            right = (v + w * self.track_m / 2) / self.wheel_radius_m
        for joints, speed in ((self._left, left), (self._right, right)):
            pybullet.setJointMotorControlArray(
                self.body, joints, pybullet.VELOCITY_CONTROL, targetVelocities=[speed] * len(joints),
                forces=[self.max_wheel_torque_nm] * len(joints), physicsClientId=self._client)

    def state(self):
        """The base_link frame's ground-truth BaseState in the odometry frame (its start pose)."""
        c = self._client
        link = pybullet.getLinkState(self.body, self._base_link, computeForwardKinematics=True, physicsClientId=c)
        world_position, world_orientation = link[4], link[5]
        position, orientation = self.to_odom(world_position, world_orientation)
        # The root body's velocity, carried to base_link (a rigid offset): v + w x r.
        root_position = pybullet.getBasePositionAndOrientation(self.body, physicsClientId=c)[0]
        v, w = pybullet.getBaseVelocity(self.body, physicsClientId=c)
        r = [a - b for a, b in zip(world_position, root_position)]
        v = (v[0] + w[1] * r[2] - w[2] * r[1], v[1] + w[2] * r[0] - w[0] * r[2], v[2] + w[0] * r[1] - w[1] * r[0])
        rotation = pybullet.getMatrixFromQuaternion(world_orientation)  # row-major, base -> world

        def in_base(vector):  # R^T vector
            return tuple(sum(rotation[3 * i + k] * vector[i] for i in range(3)) for k in range(3))
        return BaseState(tuple(position), tuple(orientation), in_base(v), in_base(w))

    def to_odom(self, world_position, world_orientation):
        """A world pose (position, quaternion xyzw) expressed in the odometry frame."""
        return pybullet.multiplyTransforms(self._world_to_odom[0], self._world_to_odom[1],
                                           world_position, world_orientation)

    def odometry(self):
        """The base's planar Odometry relative to its start pose (ground truth from the physics)."""
        state = self.state()
        x, y, z, w = state.orientation_xyzw
        yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        return Odometry(x_m=state.position_m[0], y_m=state.position_m[1], yaw_rad=yaw,
                        linear_mps=state.linear_mps[0], angular_radps=state.angular_radps[2])

    def pose_quaternion(self):
        """The base's orientation in the odometry frame as (x, y, z, w)."""
        return self.state().orientation_xyzw

    def wheel_state(self):
        """The wheel joints' JointState (WHEEL_JOINTS order): rad, rad/s, motor torque N m."""
        states = pybullet.getJointStates(self.body, self._wheels, physicsClientId=self._client)
        return JointState(WHEEL_JOINTS, tuple(s[0] for s in states), tuple(s[1] for s in states),
                          tuple(s[3] for s in states))
