#!/usr/bin/env python3
"""Arm poses (the arm manual) -> trajectory_msgs/JointTrajectory on ``arm/command``.

Poses from ``H_Topic`` go to their targets in ``config`` (YAML, degrees); after
``hold_s`` the arm goes back to the reset pose, driven by a wall-clock loop (no callback
sleeps, no rospy Timer: a stalled /clock holds the arm where it is, a /clock gone back
restarts the hold). Every target goes through the safety layer
(sk_tracking.control.guards.TargetGuard): inside the configured joint limits (within an
arm's hard maximum) and never faster than ``max_joint_speed_radps`` (a trajectory's
``move_s`` is stretched when a joint would go faster). Back to reset on shutdown.
"""

import threading

import rospy
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from sk_tracking.control.arm_poses_config import arm_config
from sk_tracking.control.guards import TargetGuard
from sk_tracking.msg import Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.guard import GuardLoop, input_time, ros_clock
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.rules.arm_poses import ArmPoseCommander

TICK_HZ = 10.0  # how often the hold time is checked


class ArmPosesNode:
    def __init__(self, config):
        self.config = config.arm
        self.rules = config.rules
        self.commander = ArmPoseCommander(self.config)
        reach = config.reach_rad
        self.clock = ros_clock()
        self.guard = TargetGuard([(-reach, reach)] * len(self.config.joint_names), config.max_joint_speed_radps,
                                 rate_hz=TICK_HZ, clock=self.clock)
        self.reader = HolisticReader(('pose',))
        self.lock = threading.Lock()
        self.sent = None  # positions of the last trajectory sent
        self.pub = rospy.Publisher('arm/command', JointTrajectory, queue_size=1, latch=True)
        self.publish(self.commander.reset_command())
        self.loop = GuardLoop(self.guard, tick=self._on_tick, on_shutdown=self._reset, name='arm_poses').start()
        rospy.Subscriber('H_Topic', Holistic, self._on_holistic, queue_size=1, buff_size=2 ** 20)

    def publish(self, command):
        if command is None:
            return
        with self.lock:
            positions = self.guard.clamp(command.positions_rad)
            if positions is None:
                return
            move_s = self.guard.move_time_s(self.sent, positions, self.config.move_s)
            self.sent = positions
        msg = JointTrajectory()
        msg.header.stamp = rospy.Time.now()
        msg.joint_names = list(self.config.joint_names)
        point = JointTrajectoryPoint()
        point.positions = list(positions)
        point.time_from_start = rospy.Duration.from_sec(move_s)
        msg.points = [point]
        if not rospy.core.is_shutdown_requested():
            rospy.loginfo('arm -> %s', command.pose)
        self.pub.publish(msg)

    def _on_holistic(self, msg):
        read = self.reader.read_or_warn(msg, 'H_Topic')
        if read is None or msg.width == 0 or msg.height == 0:
            return
        pose = read[1].get('pose')
        now = input_time(msg.header.stamp)
        self.guard.feed(now)
        with self.lock:
            if pose is None:
                self.commander.person_lost(now)
                command = self.commander.tick(now)
            else:
                command = self.commander.on_pose(self.rules.classify(pose, msg.width, msg.height), now)
        self.publish(command)

    def _on_tick(self):
        with self.lock:
            command = self.commander.tick(self.clock())
        self.publish(command)

    def _reset(self):
        self.publish(self.commander.reset_command())  # the one target a shutdown still sends


def main():
    init_node('arm_poses')
    config = build_or_exit(lambda: arm_config(private_lookup))
    ArmPosesNode(config)
    rospy.spin()


if __name__ == '__main__':
    main()
