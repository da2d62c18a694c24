#!/usr/bin/env python3
"""A simulated pan-tilt: ``pan_tilt/command`` (sensor_msgs/JointState targets) in,
``joint_states`` (sensor_msgs/JointState positions, rad) out at ``rate_hz``; joints move
at most ``max_speed_rps`` and stay inside the limits (out-of-range targets are clamped).
"""

import math
import threading

import rospy
from sensor_msgs.msg import JointState

from sk_tracking.control.pan_tilt import JointLimits, PanTiltError, SimulatedPanTilt
from sk_tracking.core.params import ParameterError
from sk_tracking.ros.demo import NodeParams, build_or_exit


class PanTiltSimNode:
    def __init__(self, p):
        limits = JointLimits(p.number('pan_min', -1.57), p.number('pan_max', 1.57),
                             p.number('tilt_min', -0.5), p.number('tilt_max', 0.8))
        self.sim = SimulatedPanTilt(limits, p.number('max_speed_rps', 2.0))
        self.names = [p.text('pan_joint', 'pan_joint'), p.text('tilt_joint', 'tilt_joint')]
        self.rate_hz = p.number('rate_hz', 50.0, 1.0, 1000.0)
        self.lock = threading.Lock()
        self.pub = rospy.Publisher('joint_states', JointState, queue_size=5)
        rospy.Subscriber('pan_tilt/command', JointState, self.on_command, queue_size=1)

    def on_command(self, msg):
        try:
            targets = {name: float(msg.position[msg.name.index(name)]) for name in self.names}
        except (ValueError, IndexError):
            rospy.logwarn_throttle(5.0, 'dropping pan_tilt/command without %s' % ', '.join(self.names))
            return
        if not all(math.isfinite(v) for v in targets.values()):
            rospy.logwarn_throttle(5.0, 'dropping non-finite pan_tilt/command')
            return
        with self.lock:
            self.sim.command(targets[self.names[0]], targets[self.names[1]])

    def spin(self):
        rate, dt_s = rospy.Rate(self.rate_hz), 1.0 / self.rate_hz
        while not rospy.is_shutdown():
            with self.lock:
                position = self.sim.step(dt_s)
            msg = JointState(name=self.names, position=list(position))
            msg.header.stamp = rospy.Time.now()
            self.pub.publish(msg)
            try:
                rate.sleep()
            except rospy.ROSInterruptException:
                break


def main():
    rospy.init_node('pan_tilt_sim')
    build_or_exit(lambda: PanTiltSimNode(NodeParams()), (ParameterError, PanTiltError)).spin()


if __name__ == '__main__':
    main()
