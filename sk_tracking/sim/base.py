"""The Husky from pybullet_data following velocity commands as a differential drive."""

import collections
import math

import pybullet
from simple_pid import PID

from sk_tracking.control.robot_control import Watchdog

#: Pose and velocity of the base in the odometry frame (its start pose): x, y in m,
#: yaw in rad (counter-clockwise), linear_mps forward speed and angular_radps yaw rate
#: in the base frame (REP 103).
Odometry = collections.namedtuple('Odometry', ['x_m', 'y_m', 'yaw_rad', 'linear_mps', 'angular_radps'])

HUSKY_URDF = 'husky/husky.urdf'
LEFT_WHEELS = ('front_left_wheel', 'rear_left_wheel')
RIGHT_WHEELS = ('front_right_wheel', 'rear_right_wheel')
HUSKY_WHEEL_RADIUS_M = 0.17775  # husky.urdf wheel cylinders
HUSKY_TRACK_M = 0.5708          # husky.urdf: wheels at y = +-0.2854


class DiffDriveBase:
    """A skid-steer Husky driven like a differential drive.

    Wheel speeds come from the command (v -/+ w * track / 2) / r; because four skidding
    wheels turn slower than that, a PI loop (simple-pid) on the measured forward speed
    and yaw rate corrects the wheel commands until the body follows the command.
    The base stops when no command arrived for ``cmd_timeout_s``.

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
    """

    def __init__(self, world, position=(0.0, 0.0), yaw_rad=0.0, cmd_timeout_s=0.5,
                 max_linear_mps=1.0, max_angular_radps=2.0, max_wheel_torque_nm=50.0,
                 wheel_radius_m=HUSKY_WHEEL_RADIUS_M, track_m=HUSKY_TRACK_M, clock=None):
        self.world = world
        self._client = world.client
        orientation = pybullet.getQuaternionFromEuler((0, 0, yaw_rad))
        self.body = pybullet.loadURDF(HUSKY_URDF, (position[0], position[1], 0.2), orientation,
                                      physicsClientId=self._client)
        joints = {pybullet.getJointInfo(self.body, j, physicsClientId=self._client)[1].decode(): j
                  for j in range(pybullet.getNumJoints(self.body, physicsClientId=self._client))}
        self._left = [joints[name] for name in LEFT_WHEELS]
        self._right = [joints[name] for name in RIGHT_WHEELS]
        self.wheel_radius_m = wheel_radius_m
        self.track_m = track_m
        self.max_linear_mps = max_linear_mps
        self.max_angular_radps = max_angular_radps
        self.max_wheel_torque_nm = max_wheel_torque_nm
        self._start = (position[0], position[1], yaw_rad)
        self._time_s = 0.0
        self.watchdog = Watchdog(cmd_timeout_s, clock or (lambda: self._time_s))
        self._command = (0.0, 0.0)
        self._pid_linear = PID(1.0, 1.0, 0.0, sample_time=None, output_limits=(-max_linear_mps, max_linear_mps))
        self._pid_angular = PID(2.0, 8.0, 0.0, sample_time=None, output_limits=(-3 * max_angular_radps, 3 * max_angular_radps))
        world.add(self)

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
            odom = self.odometry()
            self._pid_linear.setpoint = linear
            self._pid_angular.setpoint = angular
            v = linear + self._pid_linear(odom.linear_mps, dt=dt_s)
            w = angular + self._pid_angular(odom.angular_radps, dt=dt_s)
            left = (v - w * self.track_m / 2) / self.wheel_radius_m
            right = (v + w * self.track_m / 2) / self.wheel_radius_m
        for joints, speed in ((self._left, left), (self._right, right)):
            pybullet.setJointMotorControlArray(
                self.body, joints, pybullet.VELOCITY_CONTROL, targetVelocities=[speed] * len(joints),
                forces=[self.max_wheel_torque_nm] * len(joints), physicsClientId=self._client)

    def odometry(self):
        """The base's pose and velocity relative to its start pose (ground truth from the physics)."""
        (px, py, _), orientation = pybullet.getBasePositionAndOrientation(self.body, physicsClientId=self._client)
        yaw = pybullet.getEulerFromQuaternion(orientation)[2]
        (vx, vy, _), (_, _, wz) = pybullet.getBaseVelocity(self.body, physicsClientId=self._client)
        x0, y0, yaw0 = self._start
        c0, s0 = math.cos(yaw0), math.sin(yaw0)
        dx, dy = px - x0, py - y0
        c, s = math.cos(yaw), math.sin(yaw)
        return Odometry(x_m=c0 * dx + s0 * dy, y_m=-s0 * dx + c0 * dy,
                        yaw_rad=math.atan2(math.sin(yaw - yaw0), math.cos(yaw - yaw0)),
                        linear_mps=c * vx + s * vy, angular_radps=wz)

    def pose_quaternion(self):
        """The base's orientation in the odometry frame as (x, y, z, w)."""
        return tuple(pybullet.getQuaternionFromEuler((0, 0, self.odometry().yaw_rad)))
