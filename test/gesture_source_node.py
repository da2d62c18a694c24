#!/usr/bin/env python3
"""A stand-in gesture source for rostests: publishes one Gesture (~name, ~action) at ~rate_hz."""

import rospy

from sk_tracking.msg import Gesture


def main():
    rospy.init_node('gesture_source')
    name = rospy.get_param('~name', 'GO')
    action = rospy.get_param('~action', 'GO')
    rate = rospy.Rate(float(rospy.get_param('~rate_hz', 20.0)))
    pub = rospy.Publisher('gesture', Gesture, queue_size=10)
    while not rospy.is_shutdown():
        msg = Gesture(name=name, action=action, probability=0.9, source='gesture_source_node')
        msg.header.stamp = rospy.Time.now()
        pub.publish(msg)
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == '__main__':
    main()
