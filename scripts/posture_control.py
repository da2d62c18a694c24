#!/usr/bin/env python3
"""Posture control (the manual's body control): raised limbs -> sk_tracking/Gesture on ``gesture``.

Left arm raised: LEFT (the robot turns to its own left), right arm: RIGHT, left leg: GO,
right leg: BACK; sides are the person's own. A limb must be held for ``hold_frames``
frames. robot_control turns the action into a Twist. Nobody seen: an empty Gesture.
"""

import rospy

from sk_tracking.msg import Gesture, Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.rules.posture_config import posture_config


class PostureControlNode:
    def __init__(self, config):
        self.rules, self.held = config.rules, config.held
        self.reader = HolisticReader(('pose',))
        self.pub = rospy.Publisher('gesture', Gesture, queue_size=10)
        rospy.Subscriber('H_Topic', Holistic, self._on_holistic, queue_size=1, buff_size=2 ** 20)

    def _on_holistic(self, msg):
        read = self.reader.read_or_warn(msg, 'H_Topic')
        if read is None:
            return
        pose = read[1].get('pose')
        out = Gesture()
        out.header = msg.header
        out.source = 'posture'
        if pose is None or msg.width == 0 or msg.height == 0:
            self.held.reset()
        else:
            action = self.held.update(self.rules.action(pose, msg.width, msg.height))
            out.name = action.lower()
            out.action = action
            out.probability = 1.0 if action else 0.0
        self.pub.publish(out)


def main():
    init_node('posture_control')
    PostureControlNode(build_or_exit(lambda: posture_config(private_lookup)))
    rospy.spin()


if __name__ == '__main__':
    main()
