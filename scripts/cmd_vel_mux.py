#!/usr/bin/env python3
"""Velocity multiplexer: several geometry_msgs/Twist inputs, one base (``output_topic``, default ``cmd_vel``).

``config`` (default: the package's config/cmd_vel_mux.yaml) lists the inputs (name,
topic, priority 0-255, timeout_s) and the locks (std_msgs/Bool ``data`` or
sk_tracking/Alarm ``active``; true forces zero for inputs at or below the lock's
priority). The fresh input with the highest priority drives; one silent for its
timeout is ignored; every input silent gives ``stop_repeats`` zeros, then nothing. All
decisions live in sk_tracking.control.mux; what goes out goes through the safety layer
(a base's hard limits, the rate cap, the stop's zeros, the backstop, the last zero on
shutdown), ticked by sk_tracking.ros.guard.GuardLoop on the wall clock, so a stalled or
backwards /clock cannot keep the base moving. The selected
input's name goes out on ``~selected`` (std_msgs/String, latched; "" for none), the
state on /diagnostics. A bad parameter or config file ends the node with exit code 2.
"""

import os
import sys
import time

import rospkg
import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import Bool, String

from sk_tracking.control.mux import CmdVelMux
from sk_tracking.control.mux_config import LOCK_KINDS, mux_config
from sk_tracking.msg import Alarm
from sk_tracking.ros.diagnostics import Diagnostics
from sk_tracking.ros.guard import GuardLoop
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup

LOCK_TYPES = {'bool': Bool, 'alarm': Alarm}


def to_twist(values):
    twist = Twist()
    (twist.linear.x, twist.linear.y, twist.linear.z, twist.angular.x, twist.angular.y, twist.angular.z) = values
    return twist


def from_twist(msg):
    return (msg.linear.x, msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y, msg.angular.z)


class CmdVelMuxNode:
    """Wires CmdVelMux to the input, lock and output topics."""

    def __init__(self, config):
        self.config = config
        self.output = rospy.Publisher(config.output_topic, Twist, queue_size=1)
        self.selected_pub = rospy.Publisher('~selected', String, queue_size=1, latch=True)
        self.selected_pub.publish(String(''))
        self.mux = CmdVelMux(self._publish, config.inputs, config.locks, stop_repeats=config.stop_repeats,
                             rate_hz=config.rate_hz, clock=time.monotonic, warn=self._warn,
                             on_select=lambda name: self.selected_pub.publish(String(name)))
        # The mux is its own loop's "guard": its tick applies the inputs' timeouts, then the
        # safety layer's; GuardLoop also runs the backstop and the last zero on shutdown.
        self.loop = GuardLoop(self.mux, on_start=self._log_start, name='cmd_vel_mux_tick')
        self.diagnostics = Diagnostics([('velocity mux', self.mux.status)],
                                       hardware_id=rospy.resolve_name(config.output_topic))
        self.subscribers = [rospy.Subscriber(spec.topic, Twist, self._on_input, callback_args=spec.name, queue_size=10)
                            for spec in config.inputs]
        self.subscribers += [rospy.Subscriber(spec.topic, LOCK_TYPES[spec.kind], self._on_lock,
                                              callback_args=(spec.name, LOCK_KINDS[spec.kind]), queue_size=10)
                             for spec in config.locks]

    def _publish(self, values):
        self.output.publish(to_twist(values))

    @staticmethod
    def _warn(message):
        if not rospy.core.is_shutdown_requested():  # rospy logging is off limits once shutting down
            rospy.logwarn_throttle(2.0, message)

    def _on_input(self, msg, name):
        self.mux.on_input(name, from_twist(msg))

    def _on_lock(self, msg, args):
        name, field = args
        self.mux.on_lock(name, getattr(msg, field))

    def spin(self):
        """Ticks on the guard loop's wall-clock thread; the main thread only waits (see robot_control.py)."""
        self.loop.start()
        rospy.spin()

    def _log_start(self):
        describe = ', '.join('%s (%s, priority %d, %.2f s)' % (i.name, rospy.resolve_name(i.topic), i.priority,
                                                               i.timeout_s) for i in self.config.inputs)
        locks = ', '.join('%s (%s, priority %d)' % (k.name, rospy.resolve_name(k.topic), k.priority)
                          for k in self.config.locks) or 'none'
        rospy.loginfo('cmd_vel_mux: %s -> %s; locks %s', describe, rospy.resolve_name(self.config.output_topic), locks)


def main():
    init_node('cmd_vel_mux')
    default = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'config', 'cmd_vel_mux.yaml')
    config = build_or_exit(lambda: mux_config(private_lookup, default, rospy.resolve_name))
    CmdVelMuxNode(config).spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
