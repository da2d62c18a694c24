#!/usr/bin/env python3
"""Test node: publishes one Twist (``~linear_x`` m/s) on ``cmd_vel`` at ``~rate_hz`` until killed."""

import rospy
from geometry_msgs.msg import Twist


def main():
    rospy.init_node('twist_source')
    twist = Twist()
    twist.linear.x = float(rospy.get_param('~linear_x', 0.5))
    rate = rospy.Rate(float(rospy.get_param('~rate_hz', 20.0)))
    pub = rospy.Publisher('cmd_vel', Twist, queue_size=10)
    while not rospy.is_shutdown():
        pub.publish(twist)
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == '__main__':
    main()
