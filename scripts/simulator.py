#!/usr/bin/env python3
"""Headless PyBullet simulator: a Husky base on ``cmd_vel`` and an xarm6 arm on ``arm/command``.

Publishes nav_msgs/Odometry on ``odom`` (ground truth of ``base_frame`` in ``odom_frame``,
with small covariances), the same pose as the ``odom_frame -> base_frame`` transform on
/tf (``publish_tf``; the arm's ``link_base`` in ``odom_frame`` on /tf_static) and
sensor_msgs/JointState of the Husky's four wheels and the arm's six joints on
``joint_states`` (each robot's alone on ``husky/joint_states`` and ``xarm/joint_states``,
beside its description and robot_state_publisher in that namespace), all at
``rate_hz`` with one stamp; with ``publish_clock`` it also
publishes the simulated time on /clock (for nodes run with use_sim_time). Runs at ``real_time_factor`` times real time (0: as fast as
possible). The base stops when cmd_vel is silent for ``cmd_timeout_s`` (wall time, at
most 5 s); malformed commands are logged and dropped. A bad parameter ends the node with
exit code 2.

With ``follow_clock`` (video-time replays) the simulator has no clock of its own: each
/clock message steps the physics up to that time with the command it holds, then
odometry and joint states go out stamped with it (which tells the video-time publisher
the simulator has reached it); the command timeout counts in that time. With
``stamped_cmd_topic`` as well (robot control's ``~acted``, geometry_msgs/TwistStamped)
the base follows that topic instead of cmd_vel, and acknowledges each command on
``~commanded`` (std_msgs/Header): the command and the frame time it belongs to travel on
one connection, so no race between a command and the next /clock can change the path.
A /clock that goes back by more than 0.25 s (a bag played again with ``rosbag play
--clock``, a replay restarted) starts a new timeline: the simulation is reset to its
start (time 0, the base at its start pose without a command, the arm at its start), once
per jump and logged, and follows the new clock from there (sk_tracking.sim.clock_follower).
Its state (moving or stopped, rates, last command age, real-time factor) goes out on
/diagnostics.
"""

import sys
import threading
import time

import rospy
import tf2_ros
from geometry_msgs.msg import Twist, TwistStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState
from std_msgs.msg import Header
from trajectory_msgs.msg import JointTrajectory

from sk_tracking.ros.diagnostics import Diagnostics
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.ros.sim_msgs import joint_state_msg, odometry_msg, transform_msg
from sk_tracking.sim import ArmError, JointTrajectoryError
from sk_tracking.sim.arm import ARM_ROOT_LINK
from sk_tracking.sim.clock_follower import HOLD, RESET
from sk_tracking.sim.config import simulator_config
from sk_tracking.sim.health import SimulatorHealth
from sk_tracking.sim.scene import SimScene


class SimulatorNode:
    """Steps the world, wires commands in and states out; one lock guards PyBullet."""

    def __init__(self, config):
        self.config = config
        self.lock = threading.Lock()
        self.scene = SimScene(config)
        self.clock_pub = rospy.Publisher('/clock', Clock, queue_size=1) if config.publish_clock else None
        # /diagnostics (sk_tracking.sim.health): published from a wall-clock thread.
        self.health = SimulatorHealth()
        robots = [name for name, on in (('husky base', config.base), ('xarm6 arm', config.arm)) if on]
        self.diagnostics = Diagnostics([('simulated robots', self._status)],
                                       hardware_id='pybullet %s' % (' and '.join(robots) or 'world'))
        if config.base:
            self.odom_pub = rospy.Publisher('odom', Odometry, queue_size=10)
            if config.stamped_cmd_topic:
                self.commanded_pub = rospy.Publisher('~commanded', Header, queue_size=100)
                self.cmd_sub = rospy.Subscriber(config.stamped_cmd_topic, TwistStamped, self._on_stamped_twist,
                                                queue_size=100)
            else:
                # The newest Twist wins: a velocity command replaces the one before it, so
                # a queue of one loses nothing the base would follow.
                self.cmd_sub = rospy.Subscriber('cmd_vel', Twist, self._on_twist, queue_size=1)
        if config.arm:
            rospy.Subscriber('arm/command', JointTrajectory, self._on_trajectory, queue_size=1)
        self.joint_pub = rospy.Publisher('joint_states', JointState, queue_size=10)
        # Each robot's joints alone in its own namespace, where its robot_state_publisher
        # listens (one that hears another robot's joints warns about each).
        self.robot_joint_pubs = {name: rospy.Publisher(ns + '/joint_states', JointState, queue_size=10)
                                 for name, ns, on in (('base', 'husky', config.base), ('arm', 'xarm', config.arm))
                                 if on}
        self.tf_pub = tf2_ros.TransformBroadcaster() if config.publish_tf and config.base else None
        if config.publish_tf and config.arm:
            # The arm stands still in the world (a reset puts it back in the same place), so
            # where it is in the odometry frame never changes.
            position, orientation = self.scene.arm.link_pose(ARM_ROOT_LINK)
            if self.scene.base is not None:
                position, orientation = self.scene.base.to_odom(position, orientation)
            self.static_tf_pub = tf2_ros.StaticTransformBroadcaster()
            self.static_tf_pub.sendTransform(transform_msg(position, orientation, rospy.Time.now(),
                                                           config.odom_frame, ARM_ROOT_LINK))

    def _status(self):
        with self.lock:
            return self.health.status(self.scene.world.time_s, self.scene.base.command if self.scene.base else None)

    def _on_twist(self, msg):
        with self.lock:
            self.scene.base.set_twist(msg.linear.x, msg.angular.z)
        self.health.commands.tick()

    def _on_stamped_twist(self, msg):
        with self.lock:
            self.scene.base.set_twist(msg.twist.linear.x, msg.twist.angular.z)
        self.health.commands.tick()
        self.commanded_pub.publish(msg.header)

    def _on_trajectory(self, msg):
        points = [(tuple(p.positions), p.time_from_start.to_sec()) for p in msg.points]
        try:
            with self.lock:
                self.scene.arm.follow(msg.joint_names, points)
        except (ArmError, JointTrajectoryError) as exc:
            rospy.logwarn_throttle(2.0, 'arm/command dropped: %s' % exc)

    def _on_clock(self, msg):
        now_s = msg.clock.to_sec()
        with self.lock:
            follow = self.scene.follow_clock(now_s)
            if follow.action == HOLD:
                rospy.logwarn_throttle(5.0, '/clock went back to %.3f s, %.3f s behind the simulation: holding until '
                                       'it catches up' % (now_s, follow.back_s))
                return
            if follow.action == RESET:
                # A new timeline (the bag played again): back to the start, as tf's
                # buffers clear on a jump back. Logged once per jump: the next clocks step on.
                rospy.logwarn('simulator: /clock went back %.3f s to %.3f s (a replay started over): reset to the '
                              'start (time 0, start pose, no command; reset %d)'
                              % (follow.back_s, now_s, self.scene.clock.resets))
            if (self.config.wait_for_command and self.scene.base is not None
                    and self.cmd_sub.get_num_connections() == 0):
                rospy.logwarn_throttle(5.0, 'simulator: waiting for a publisher on %s before acknowledging /clock'
                                       % self.cmd_sub.resolved_name)
                return
            self._publish_states(msg.clock)

    def spin(self):
        if self.config.follow_clock:
            rospy.Subscriber('/clock', Clock, self._on_clock, queue_size=1000)
            rospy.loginfo('simulator: %s%s, following /clock', 'husky ' if self.scene.base else '',
                          'xarm6' if self.scene.arm else '')
            rospy.spin()
            self.scene.close()
            return
        period_s = 1.0 / self.config.rate_hz
        rospy.loginfo('simulator: %s%s, %.0f Hz, real-time factor %s', 'husky ' if self.scene.base else '',
                      'xarm6 (%s)' % ', '.join(self.scene.arm.joint_names) if self.scene.arm else '',
                      self.config.rate_hz, self.config.real_time_factor or 'max')
        wall_start_s = time.monotonic()
        while not rospy.is_shutdown():
            with self.lock:
                self.scene.world.run_for(period_s)
                self._publish_states()
            if self.config.real_time_factor > 0:
                delay_s = wall_start_s + self.scene.world.time_s / self.config.real_time_factor - time.monotonic()
                self.health.behind_s = max(-delay_s, 0.0)
                if delay_s > 0:
                    time.sleep(delay_s)
                elif delay_s < -1.0:
                    rospy.logwarn_throttle(10.0, 'simulator is %.1f s behind real time' % -delay_s)
        self.scene.close()

    def _publish_states(self, stamp=None):
        self.health.states.tick()
        if stamp is not None:
            pass  # following /clock: the time it was told
        elif self.clock_pub is not None:
            stamp = rospy.Time.from_sec(self.scene.world.time_s)
            self.clock_pub.publish(Clock(clock=stamp))
        else:
            stamp = rospy.Time.now()
        states = {}
        base, arm = self.scene.base, self.scene.arm
        if base is not None:
            state = base.state()
            self.odom_pub.publish(odometry_msg(state, stamp, self.config.odom_frame, self.config.base_frame))
            if self.tf_pub is not None:
                self.tf_pub.sendTransform(transform_msg(state.position_m, state.orientation_xyzw, stamp,
                                                        self.config.odom_frame, self.config.base_frame))
            states['base'] = base.wheel_state()
        if arm is not None:
            states['arm'] = arm.joint_state()
        self.joint_pub.publish(joint_state_msg(states.values(), stamp))
        for name, state in states.items():
            self.robot_joint_pubs[name].publish(joint_state_msg([state], stamp))


def main():
    init_node('simulator')
    config = build_or_exit(lambda: simulator_config(private_lookup))
    SimulatorNode(config).spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
