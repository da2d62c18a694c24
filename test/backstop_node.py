#!/usr/bin/env python3
"""rostest node: /clock stops mid-drive (video time) and robot control still sends zero,
after sync_timeout_s of wall time; /diagnostics, on the wall clock, says why. When /clock
and the gestures come back, it drives again."""

import os
import sys
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from cmd_vel_probe import STOP_BOUND_S, TwistProbe, gesture, is_zero  # noqa: E402
from ros_helpers import DEADLINE_S, Collector, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.msg import Gesture  # noqa: E402

SYNC_TIMEOUT_S = 1.5  # backstop.test
FRAME_S = 0.05


class VideoTime:
    """A stand-in for the video-time publisher: /clock one frame on, then a GO stamped with it."""

    def __init__(self):
        self.clock_pub = rospy.Publisher('/clock', Clock, queue_size=10)
        self.gesture_pub = rospy.Publisher('gesture', Gesture, queue_size=10)
        self.now = rospy.Time.from_sec(1.0)
        self.last_gesture_s = None
        self.running = threading.Event()
        self.thread = None

    def start(self):
        self.running.set()
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def stop(self):
        """Stops /clock and the gestures together (the publisher died)."""
        self.running.clear()
        self.thread.join()
        return self.last_gesture_s

    def _loop(self):
        while self.running.is_set() and not rospy.is_shutdown():
            self.now += rospy.Duration.from_sec(FRAME_S)
            self.clock_pub.publish(Clock(clock=self.now))
            msg = gesture('GO', 'GO')
            msg.header.stamp = self.now
            self.gesture_pub.publish(msg)
            self.last_gesture_s = time.monotonic()
            time.sleep(FRAME_S)


def robot_control_status(collector):
    for array in reversed(collector.messages()):
        for status in array.status:
            if status.name == 'robot_control: velocity output':
                return status
    return None


class Backstop(unittest.TestCase):
    def test_stalled_clock_mid_drive_gives_zero_after_sync_timeout_s_of_wall_time(self):
        rospy.init_node('backstop_test')
        probe = TwistProbe(('cmd_vel',))
        diagnostics = Collector('/diagnostics', DiagnosticArray)
        video = VideoTime()
        wait_for_connections(video.gesture_pub)
        video.start()
        moving = probe.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', DEADLINE_S)
        self.assertIsNotNone(moving, 'robot control never drove in video time')

        last_gesture_s = video.stop()
        zero = probe.wait_for(is_zero, 'cmd_vel', SYNC_TIMEOUT_S + STOP_BOUND_S, after_s=last_gesture_s)
        self.assertIsNotNone(zero, 'no zero Twist after /clock stopped mid-drive')
        delay_s = zero[0] - last_gesture_s
        rospy.loginfo('zero %.3f s after the last gesture (sync_timeout_s %.1f)', delay_s, SYNC_TIMEOUT_S)
        # Not the ROS-time watchdog (ROS time stood still): the wall-clock backstop.
        self.assertGreaterEqual(delay_s, SYNC_TIMEOUT_S - 0.1)
        moving_before = [t for s, t in probe.messages('cmd_vel') if last_gesture_s < s < zero[0]]
        self.assertTrue(all(t.linear.x > 0 for t in moving_before))

        diagnostics.take()
        status = wait_for(lambda: robot_control_status(diagnostics),
                          lambda s: s is not None and 'wall time' in s.message, DEADLINE_S,
                          "robot control's status naming the backstop, while /clock stands still")
        self.assertIn('stopped (no gesture for 1.5 s of wall time)', status.message)
        self.assertEqual(status.level, 1)

        # /clock and gestures back: it drives again.
        resumed_s = time.monotonic()
        video.start()
        try:
            self.assertIsNotNone(probe.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', DEADLINE_S, after_s=resumed_s),
                                 'no motion after /clock came back')
        finally:
            video.stop()


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'backstop', Backstop)
