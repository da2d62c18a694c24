#!/usr/bin/env python3
"""Steers a drone by hand gestures read from ``H_Topic``.

Publishes ``takeoff``, ``land``, ``emergency`` (std_msgs/Empty), ``flip``
(std_msgs/String l/r/f/b), ``drone/cmd_vel`` (geometry_msgs/Twist; the drone's own,
not the global ``cmd_vel`` a ground robot may follow) and ``gesture``
(sk_tracking/Gesture). The interpreter is ``rules`` (the drone rule set) or ``learned``
(a trained bundle, parameter ``model``). Zero Twist when no hand is seen, when no
message arrived for ``timeout_s``, and on shutdown, which also lands the drone.
"""

import os
import threading

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import Empty, String

from sk_tracking.control.drone import ZERO_TWIST, DroneCommander, DroneConfig, DroneConfigError, RulesInterpreter
from sk_tracking.core.params import ParameterError
from sk_tracking.msg import Gesture, Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.demo import NodeParams, build_or_exit
from sk_tracking.rules.hand import HAND_CHOICES, ExtensionRules, HandRuleError, select_hand

CMD_VEL_TOPIC = 'drone/cmd_vel'
MESSAGE_TYPES = {'empty': Empty, 'string': String}
DEFAULT_CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'config', 'drone_gestures.yaml')


def make_interpreter(p):
    kind = p.text('interpreter', 'rules', ('rules', 'learned'))
    if kind == 'rules':
        return RulesInterpreter(ExtensionRules(p.number('finger_margin', 0.2), p.number('thumb_margin', 0.1)))
    from sk_tracking.control.drone import LearnedInterpreter
    return LearnedInterpreter.load(p.text('model', ''), p.text('data_dir', '~/.ros/sk_tracking'))


class DroneControlNode:
    def __init__(self, p):
        self.config = DroneConfig.from_yaml(p.text('config', DEFAULT_CONFIG), max_linear_mps=p.number('max_linear_mps', 1.0, 0.0),
                                            max_angular_rps=p.number('max_angular_rps', 1.5, 0.0))
        self.hand = p.text('hand', 'any', HAND_CHOICES)
        self.timeout_s = p.number('timeout_s', 0.5, 0.05)
        self.interpreter = make_interpreter(p)
        self.commander = DroneCommander(self.config)
        self.reader = HolisticReader()
        self.lock = threading.Lock()
        self.last_msg_s = None
        self.cmd_pub = rospy.Publisher(CMD_VEL_TOPIC, Twist, queue_size=1)
        self.gesture_pub = rospy.Publisher('gesture', Gesture, queue_size=10)
        self.pubs = {topic: rospy.Publisher(topic, MESSAGE_TYPES[kind], queue_size=5)
                     for topic, kind in self.config.topics().items()}
        if 'land' not in self.pubs:
            self.pubs['land'] = rospy.Publisher('land', Empty, queue_size=5)
        rospy.Subscriber('H_Topic', Holistic, self.on_holistic, queue_size=1)
        rospy.Timer(rospy.Duration(self.timeout_s / 2.0), self.on_watchdog)
        rospy.on_shutdown(self.on_shutdown)

    def publish_twist(self, twist):
        msg = Twist()
        (msg.linear.x, msg.linear.y, msg.linear.z), (msg.angular.x, msg.angular.y, msg.angular.z) = twist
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
            self.last_msg_s = rospy.get_time()
            out = self.commander.update(gesture, probability, hand is not None)
            for command in out.fire:
                rospy.loginfo('gesture %s -> %s', gesture, command.action)
                self.pubs[command.topic].publish(String(data=command.data) if command.type == 'string' else Empty())
            self.publish_twist(out.twist)
        self.gesture_pub.publish(Gesture(header=msg.header, name=gesture, probability=probability,
                                         action=out.action, source=self.interpreter.name))

    def on_watchdog(self, _event):
        with self.lock:
            stale = self.last_msg_s is None or rospy.get_time() - self.last_msg_s > self.timeout_s
            if stale:
                if self.last_msg_s is not None:
                    rospy.logwarn_throttle(5.0, 'no H_Topic for %.1f s: zero motion' % self.timeout_s)
                self.commander.reset()
                self.publish_twist(ZERO_TWIST)

    def on_shutdown(self):
        self.publish_twist(ZERO_TWIST)
        self.pubs['land'].publish(Empty())
        rospy.sleep(0.3)  # let the last zero and land leave before the node goes


def main():
    rospy.init_node('drone_control')
    build_or_exit(lambda: DroneControlNode(NodeParams()),
                  (ParameterError, HandRuleError, DroneConfigError))
    rospy.spin()


if __name__ == '__main__':
    main()
