#!/usr/bin/env python3
"""rostest node: with publish_clock the simulator drives /clock, faster than real time when asked."""

import sys
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock

FACTOR = 4.0  # real_time_factor in sim_clock.test


class SimClock(unittest.TestCase):
    def test_clock_runs_faster_than_wall_and_stamps_odom(self):
        rospy.init_node('sim_clock_test')
        self.assertTrue(rospy.get_param('/use_sim_time'))
        first = rospy.wait_for_message('/clock', Clock, timeout=20.0).clock.to_sec()
        wall0 = time.monotonic()
        time.sleep(2.0)
        last = rospy.wait_for_message('/clock', Clock, timeout=5.0).clock.to_sec()
        ratio = (last - first) / (time.monotonic() - wall0)
        rospy.loginfo('sim time ran %.2f times faster than wall time (asked %.1f)', ratio, FACTOR)
        self.assertGreater(ratio, 0.6 * FACTOR)
        self.assertLess(ratio, 1.3 * FACTOR)
        odom = rospy.wait_for_message('odom', Odometry, timeout=5.0)
        now = rospy.get_time()  # sim time, from /clock
        self.assertLess(abs(odom.header.stamp.to_sec() - now), 1.0)


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'sim_clock', SimClock, sys.argv)
