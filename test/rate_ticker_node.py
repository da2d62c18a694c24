#!/usr/bin/env python3
"""A node as most ROS nodes are written: std_msgs/String on ``wall_tick`` at 5 Hz, paced by
rospy.Rate, which counts ROS time. Under a stale /use_sim_time and no /clock it sends one
message and then waits for ever (test_sim_time_restore.py)."""

import rospy
from std_msgs.msg import String


def main():
    rospy.init_node('rate_ticker')
    pub = rospy.Publisher('wall_tick', String, queue_size=1)
    rate = rospy.Rate(5)
    while not rospy.is_shutdown():
        pub.publish(String(data='tick'))
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == '__main__':
    main()
