#!/usr/bin/env python3
"""The input of one mover (``~mover``, a name of mover_inputs.movers()) at ``~rate_hz``, as
its own process, so the movers' stop rostest can kill it (SIGKILL: no goodbye)."""

import os
import sys

import rospy

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from mover_inputs import movers  # noqa: E402


def main():
    rospy.init_node('mover_feed')
    topic, cls, make = movers()[rospy.get_param('~mover')]['input']
    pub = rospy.Publisher(topic, cls, queue_size=10)
    rate = rospy.Rate(float(rospy.get_param('~rate_hz', 20.0)))
    while not rospy.is_shutdown():
        pub.publish(make(rospy.Time.now()))
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == '__main__':
    main()
