#!/usr/bin/env python3
"""rostest node: a gesture flood does not become a Twist flood.

Gestures alternate GO / STOP as fast as this node can publish them (about 1 kHz); over
the flood window robot control (rate_hz 20) must send no more than 20 Twists a second,
plus the one stop a second that may skip the wait. The count is an upper bound over a
long window, which a slow machine can only lower.
"""

import os
import sys
import time
import unittest

import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cmd_vel_probe import TwistProbe, gesture  # noqa: E402
from ros_helpers import DEADLINE_S, wait_for_connections  # noqa: E402

from sk_tracking.msg import Gesture  # noqa: E402

RATE_HZ = 20.0      # robot_control's rate_hz in robot_control_flood.test
FLOOD_S = 5.0
URGENT_STOPS_HZ = 1.0  # robot_control.URGENT_STOP_INTERVAL_S: stops that skip the wait
SLACK = 1.02           # 1 % spacing tolerance in the library


class RobotControlFlood(unittest.TestCase):

    def test_gestures_alternating_at_1khz_give_at_most_rate_hz_twists(self):
        probe = TwistProbe(('cmd_vel',))
        pub = rospy.Publisher('gesture', Gesture, queue_size=1000)
        wait_for_connections(pub)
        wait_for_connections(probe.subscribers[0])
        sent = 0
        start_s = time.monotonic()
        while time.monotonic() - start_s < FLOOD_S:
            pub.publish(gesture('GO', 'GO' if sent % 2 else 'STOP'))
            sent += 1
            time.sleep(0.001)
        end_s = time.monotonic()
        window_s = end_s - start_s
        twists = [t for t, _ in probe.messages('cmd_vel') if start_s <= t <= end_s]
        rospy.loginfo('flood: %d gestures (%.0f/s) gave %d Twists (%.1f/s) in %.2f s', sent, sent / window_s,
                      len(twists), len(twists) / window_s, window_s)
        # Far above rate_hz even on a slow, busy machine (the point is input past the rate).
        self.assertGreater(sent / window_s, 5 * RATE_HZ, 'the flood was too slow to test anything')
        self.assertGreater(len(twists), 0, 'robot control sent nothing during the flood')
        self.assertLessEqual(len(twists), (RATE_HZ + URGENT_STOPS_HZ) * window_s * SLACK + 2,
                             '%d Twists in %.2f s: past rate_hz %g' % (len(twists), window_s, RATE_HZ))
        probe.wait_stopped(('cmd_vel',), timeout_s=DEADLINE_S)  # and it stops when the flood ends


if __name__ == '__main__':
    rospy.init_node('robot_control_flood_test')
    rostest.rosrun('sk_tracking', 'robot_control_flood', RobotControlFlood)
