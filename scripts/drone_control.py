#!/usr/bin/env python3
"""Steers a drone by hand gestures read from ``H_Topic``.

Publishes ``takeoff``, ``land``, ``emergency`` (std_msgs/Empty), ``flip``
(std_msgs/String l/r/f/b), ``drone/cmd_vel`` (geometry_msgs/Twist; the drone's own,
not the global ``cmd_vel`` a ground robot may follow) and ``gesture``
(sk_tracking/Gesture). The interpreter is ``rules`` (the drone rule set) or ``learned``
(a trained bundle, parameter ``model``). The Twist goes through the safety layer
(sk_tracking.control.guards.VelocityGuard on a wall-clock loop): speeds bounded by a
drone's hard maxima, zero when no hand is seen, when no message arrived for
``timeout_s``, after ``sync_timeout_s`` of wall time whatever /clock does, when /clock
goes back, and on shutdown, which also lands the drone.
"""

import os
import threading

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import Empty, String

from sk_tracking.control.drone_commander import DroneCommander
from sk_tracking.control.drone_control_config import drone_control_config
from sk_tracking.control.guards import VelocityGuard
from sk_tracking.msg import Gesture, Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.guard import GuardLoop, input_time, ros_clock, throttled_warn
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.rules.hand import select_hand

CMD_VEL_TOPIC = 'drone/cmd_vel'
MESSAGE_TYPES = {'empty': Empty, 'string': String}
DEFAULT_CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'config', 'drone_gestures.yaml')


class DroneControlNode:
    def __init__(self, config):
        self.config = config.drone
        self.hand = config.hand
        self.interpreter = config.interpreter
        self.commander = DroneCommander(self.config)
        self.reader = HolisticReader()
        self.lock = threading.Lock()
        self.cmd_pub = rospy.Publisher(CMD_VEL_TOPIC, Twist, queue_size=1)
        self.gesture_pub = rospy.Publisher('gesture', Gesture, queue_size=10)
        self.pubs = {topic: rospy.Publisher(topic, MESSAGE_TYPES[kind], queue_size=5)
                     for topic, kind in self.config.topics().items()}
        if 'land' not in self.pubs:
            self.pubs['land'] = rospy.Publisher('land', Empty, queue_size=5)
        self.guard = VelocityGuard(self._send, config.limits, clock=ros_clock(), warn=throttled_warn(),
                                   input_name='landmarks', **config.timing)
        self.loop = GuardLoop(self.guard, tick=self._tick, on_shutdown=self._land, name='drone_control').start()
        rospy.Subscriber('H_Topic', Holistic, self.on_holistic, queue_size=1)

    def _send(self, values):
        msg = Twist()
        (msg.linear.x, msg.linear.y, msg.linear.z), (msg.angular.x, msg.angular.y, msg.angular.z) = \
            values[:3], values[3:]
        self.cmd_pub.publish(msg)

    def on_holistic(self, msg):
        read = self.reader.read_or_warn(msg, 'H_Topic')
        if read is None:
            return
        side, hand = select_hand(read[1], self.hand)
        gesture, probability = '', 0.0
        if hand is not None and msg.width and msg.height:
            gesture, probability = self.interpreter.interpret(hand, msg.width, msg.height, side)
        with self.lock:
            out = self.commander.update(gesture, probability, hand is not None)
            for command in out.fire:
                rospy.loginfo('gesture %s -> %s', gesture, command.action)
                self.pubs[command.topic].publish(String(data=command.data) if command.type == 'string' else Empty())
        self.guard.command(out.twist[0] + out.twist[1], out.action or 'no hand', input_time(msg.header.stamp))
        self.gesture_pub.publish(Gesture(header=msg.header, name=gesture, probability=probability,
                                         action=out.action, source=self.interpreter.name))

    def _tick(self):
        if not self.guard.fresh():
            with self.lock:
                self.commander.reset()  # a held gesture does not survive the input's silence
        self.guard.tick()

    def _land(self):
        self.pubs['land'].publish(Empty())


def main():
    init_node('drone_control')
    config = build_or_exit(lambda: drone_control_config(private_lookup, DEFAULT_CONFIG))
    DroneControlNode(config)
    rospy.spin()


if __name__ == '__main__':
    main()
