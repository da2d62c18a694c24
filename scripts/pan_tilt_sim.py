#!/usr/bin/env python3
"""A simulated pan-tilt: ``pan_tilt/command`` (sensor_msgs/JointState targets) in,
``joint_states`` (sensor_msgs/JointState positions, rad) out at ``rate_hz``; joints move
at most ``max_speed_rps`` and stay inside the limits (out-of-range targets are clamped).
A device, so the speed and limits have the safety layer's hard bounds for a pan-tilt; it
steps on the wall clock (time.sleep), so a stalled or backwards /clock never freezes it.
"""

import math
import threading
import time

import rospy
from sensor_msgs.msg import JointState

from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.sim.device_config import pan_tilt_sim_config


class PanTiltSimNode:
    def __init__(self, config):
        self.sim, self.names, self.rate_hz = config.sim, config.names, config.rate_hz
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
        dt_s = 1.0 / self.rate_hz
        next_s = time.monotonic()
        while not rospy.is_shutdown():
            with self.lock:
                position = self.sim.step(dt_s)
            msg = JointState(name=self.names, position=list(position))
            msg.header.stamp = rospy.Time.now()
            self.pub.publish(msg)
            next_s = max(next_s + dt_s, time.monotonic() - dt_s)  # wall clock, not /clock
            time.sleep(max(next_s - time.monotonic(), 0.0))


def main():
    init_node('pan_tilt_sim')
    PanTiltSimNode(build_or_exit(lambda: pan_tilt_sim_config(private_lookup))).spin()


if __name__ == '__main__':
    main()
