#!/usr/bin/env python3
"""A deliberately slow gesture source for video_time_lockstep.test.

Classifies each Holistic message with a small pose rule (both wrists above the nose: UP
-> GO; both wrists far out beside the shoulders: OUT -> LEFT; else DOWN -> STOP; nobody:
"") and sleeps a random ``0..max_delay_s`` before publishing the Gesture (stamped with
the frame's header): a slow, uneven machine. ``rule`` is imported by the test node too.
"""

import random
import time

import rospy

from sk_tracking.msg import Gesture, Holistic
from sk_tracking.perception.landmarks import Pose
from sk_tracking.ros.convert import HolisticReader

ACTIONS = {'UP': 'GO', 'OUT': 'LEFT', 'DOWN': 'STOP'}


def rule(landmarks):
    """(name, action) of one frame's landmarks (dict part -> (n, 4) array or None)."""
    pose = landmarks.get('pose')
    if pose is None:
        return '', ''
    nose, lw, rw = pose[Pose.NOSE], pose[Pose.LEFT_WRIST], pose[Pose.RIGHT_WRIST]
    ls, rs = pose[Pose.LEFT_SHOULDER], pose[Pose.RIGHT_SHOULDER]
    width = abs(ls[0] - rs[0]) or 1e-6
    if lw[1] < nose[1] and rw[1] < nose[1]:
        name = 'UP'
    elif abs(lw[0] - ls[0]) > 0.8 * width and abs(rw[0] - rs[0]) > 0.8 * width:
        name = 'OUT'
    else:
        name = 'DOWN'
    return name, ACTIONS[name]


def main():
    rospy.init_node('lockstep_gesture')
    max_delay_s = float(rospy.get_param('~max_delay_s', 0.0))
    rng = random.Random(int(rospy.get_param('~seed', 1)))
    reader = HolisticReader()
    pub = rospy.Publisher('gesture', Gesture, queue_size=10)

    def on_holistic(msg):
        got = reader.read_or_warn(msg, 'H_Topic')
        if got is None:
            return
        name, action = rule(got[1])
        time.sleep(rng.uniform(0.0, max_delay_s))
        pub.publish(Gesture(header=msg.header, name=name, probability=1.0 if name else 0.0,
                            action=action, source='lockstep rule'))
    # queue_size=1, as the real detector: a frame sent while it is busy replaces the last.
    rospy.Subscriber('H_Topic', Holistic, on_holistic, queue_size=1)
    rospy.spin()


if __name__ == '__main__':
    main()
