#!/usr/bin/env python3
"""A slow simulator's view of /clock, for video_time_slow_simulator.test.

Relays every /clock message to ``clock_out`` (remapped to what the simulator reads as its
/clock) a random ``min_delay_s..max_delay_s`` wall seconds late, one after the other in
order: the simulator then reaches frame k's time, and stamps its odometry with it, long
after the publisher moved /clock, as a slow or busy simulator would. Only the
publisher's wait for the simulator's odometry (``clock_sync_topics``) keeps frame k's
command from reaching the simulator before it has stepped to frame k's time.
"""

import random
import time

import rospy
from rosgraph_msgs.msg import Clock


def main():
    rospy.init_node('slow_clock_relay')
    min_delay_s = float(rospy.get_param('~min_delay_s', 0.05))
    max_delay_s = float(rospy.get_param('~max_delay_s', 0.2))
    rng = random.Random(int(rospy.get_param('~seed', 1)))
    # Latched like the publisher's /clock: a late subscriber still learns the time.
    pub = rospy.Publisher('clock_out', Clock, queue_size=1000, latch=True)

    def on_clock(msg):
        time.sleep(rng.uniform(min_delay_s, max_delay_s))  # wall time: /clock is what is late
        pub.publish(msg)
    # One callback thread: the delays add up, and the order is kept.
    rospy.Subscriber('/clock', Clock, on_clock, queue_size=1000)
    rospy.spin()


if __name__ == '__main__':
    main()
