#!/usr/bin/env python3
"""The Robomaster report's movement node: ``/cmd_command`` averaged every ``period_s`` -> Twist on ``rccar/cmd_vel``.

linear.x = mean movement * velocity_speed, angular.z = mean direction * direction_speed
(positive turns left, REP 103). An empty window sends zero. The Twist goes through the
safety layer (sk_tracking.control.guards.VelocityGuard on a wall-clock loop): speeds
bounded by an rc-car's hard maxima, zero when commands stop for ``timeout_s``, after
``sync_timeout_s`` of wall time whatever /clock does, when /clock goes back, and on
shutdown. The Twist topic is the car's own (``rccar/cmd_vel``), not the global
``cmd_vel`` another demo may drive: remap it to the base's topic, or feed it to
cmd_vel_mux.
"""

import threading

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import String

from sk_tracking.control.guards import VelocityGuard
from sk_tracking.control.rccar import RcCommandFormatError, parse_command
from sk_tracking.control.rccar_config import rccar_movement_config
from sk_tracking.control.safety import Periodic
from sk_tracking.ros.guard import GuardLoop, input_time, ros_clock, throttled_warn
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup

CMD_VEL_TOPIC = 'rccar/cmd_vel'


class RcCarMovementNode:
    def __init__(self, config):
        self.averager = config.averager
        self.topic = config.topic
        self.lock = threading.Lock()
        self.clock = ros_clock()
        self.window = Periodic(config.period_s)
        self.pub = rospy.Publisher(CMD_VEL_TOPIC, Twist, queue_size=1)
        self.guard = VelocityGuard(self._send, config.limits, clock=self.clock, warn=throttled_warn(),
                                   input_name='command', **config.timing)
        self.loop = GuardLoop(self.guard, tick=self._tick, name='rccar_movement').start()
        rospy.Subscriber(self.topic, String, self._on_command, queue_size=50)

    def _send(self, values):
        twist = Twist()
        twist.linear.x, twist.angular.z = values
        self.pub.publish(twist)

    def _on_command(self, msg):
        try:
            d, m = parse_command(msg.data)
        except RcCommandFormatError as exc:
            rospy.logwarn_throttle(5.0, 'dropping %s: %s' % (self.topic, exc))
            return
        with self.lock:
            self.averager.add(d, m)
        self.guard.feed(input_time(rospy.Time(0)))

    def _tick(self):
        """Once per window the mean becomes the target; the guard sends and stops it."""
        now = self.clock()
        if self.window.due(now):
            with self.lock:
                speed, turn = self.averager.flush()
            self.guard.set_target((speed, turn), 'empty window', now)
        self.guard.tick(now)


def main():
    init_node('rccar_movement')
    RcCarMovementNode(build_or_exit(lambda: rccar_movement_config(private_lookup)))
    rospy.spin()


if __name__ == '__main__':
    main()
