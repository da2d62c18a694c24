#!/usr/bin/env python3
"""Prints every Twist on ``cmd_vel`` as ``CMD <monotonic s> <linear.x> <angular.z>``, flushed.

For tests whose nodes run where the test process cannot subscribe (another network
namespace): the system-wide monotonic clock lets the test time what it reads.
"""

import sys
import time

import rospy
from geometry_msgs.msg import Twist


def on_twist(msg):
    sys.stdout.write('CMD %.4f %.4f %.4f\n' % (time.monotonic(), msg.linear.x, msg.angular.z))
    sys.stdout.flush()


def main():
    rospy.init_node('cmd_vel_probe', anonymous=True)
    rospy.Subscriber('cmd_vel', Twist, on_twist, queue_size=100)
    rospy.spin()


if __name__ == '__main__':
    main()
