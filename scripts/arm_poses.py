#!/usr/bin/env python3
"""Arm poses (the arm manual) -> trajectory_msgs/JointTrajectory on ``arm/command``.

Poses from ``H_Topic`` go to their targets in ``config`` (YAML, degrees); after
``hold_s`` the arm goes back to the reset pose, driven by a timer (no callback sleeps).
Also back to reset on shutdown.
"""

import threading

import rospy
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from sk_tracking.core.params import MISSING, ParameterError, parse_float
from sk_tracking.msg import Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.params import build_or_exit, private_lookup
from sk_tracking.rules.arm_poses import ArmConfigError, ArmPoseCommander, load_arm_config
from sk_tracking.rules.body import ArmPoseRules, BodyRuleError


class ArmPosesNode:
    def __init__(self):
        path = private_lookup('config')
        if path is MISSING or not path:
            raise ParameterError('parameter config (path of arm_poses.yaml) is required')
        self.config = load_arm_config(path)
        hold = private_lookup('hold_s')  # overrides the YAML's hold_s
        if hold is not MISSING:
            self.config = self.config._replace(hold_s=parse_float(hold, 'hold_s', 0.01))
        vis = private_lookup('min_visibility')
        self.rules = ArmPoseRules(min_visibility=parse_float(0.5 if vis is MISSING else vis, 'min_visibility',
                                                             0.0, 1.0))
        self.commander = ArmPoseCommander(self.config)
        self.reader = HolisticReader(('pose',))
        self.lock = threading.Lock()
        self.pub = rospy.Publisher('arm/command', JointTrajectory, queue_size=1, latch=True)
        rospy.Subscriber('H_Topic', Holistic, self._on_holistic, queue_size=1, buff_size=2 ** 20)
        self.timer = rospy.Timer(rospy.Duration(0.1), self._on_timer)
        self.publish(self.commander.reset_command())

    def publish(self, command):
        if command is None:
            return
        msg = JointTrajectory()
        msg.header.stamp = rospy.Time.now()
        msg.joint_names = list(self.config.joint_names)
        point = JointTrajectoryPoint()
        point.positions = list(command.positions_rad)
        point.time_from_start = rospy.Duration(self.config.move_s)
        msg.points = [point]
        rospy.loginfo('arm -> %s', command.pose)
        self.pub.publish(msg)

    def _on_holistic(self, msg):
        read = self.reader.read_or_warn(msg, 'H_Topic')
        if read is None or msg.width == 0 or msg.height == 0:
            return
        pose = read[1].get('pose')
        now = rospy.get_time()
        with self.lock:
            if pose is None:
                self.commander.person_lost(now)
                command = self.commander.tick(now)
            else:
                command = self.commander.on_pose(self.rules.classify(pose, msg.width, msg.height), now)
        self.publish(command)

    def _on_timer(self, _event):
        with self.lock:
            command = self.commander.tick(rospy.get_time())
        self.publish(command)

    def stop(self):
        self.timer.shutdown()
        self.publish(self.commander.reset_command())
        rospy.sleep(0.2)


def main():
    rospy.init_node('arm_poses')
    node = build_or_exit(ArmPosesNode, (ParameterError, ArmConfigError, BodyRuleError))
    rospy.on_shutdown(node.stop)
    rospy.spin()


if __name__ == '__main__':
    main()
