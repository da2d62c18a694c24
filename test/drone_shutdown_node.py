#!/usr/bin/env python3
"""Starts drone_control, interrupts it, and checks the land and zero-Twist it sends on the way out."""

import os
import signal
import subprocess
import sys
import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from std_msgs.msg import Empty

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'scripts', 'drone_control.py')


class DroneShutdownTest(unittest.TestCase):
    def test_shutdown_lands_and_zeroes_motion(self):
        events = []
        lock = threading.Lock()

        def record(kind):
            def callback(msg):
                with lock:
                    events.append((kind, msg))
            return callback
        rospy.Subscriber('shutdown_case/land', Empty, record('land'), queue_size=10)
        rospy.Subscriber('shutdown_case/cmd_vel', Twist, record('cmd_vel'), queue_size=10)
        proc = subprocess.Popen([sys.executable, SCRIPT, '__name:=drone_control_shutdown',
                                 '__ns:=/shutdown_case'], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True)
        try:
            # Wait until the node is up: its watchdog publishes zero Twists while no landmarks come.
            deadline = time.monotonic() + 40
            while time.monotonic() < deadline:
                with lock:
                    if any(kind == 'cmd_vel' for kind, _ in events):
                        break
                time.sleep(0.1)
            with lock:
                self.assertTrue(any(kind == 'cmd_vel' for kind, _ in events), 'drone_control never came up')
                self.assertFalse(any(kind == 'land' for kind, _ in events), 'landed before shutdown')
                events.clear()
            proc.send_signal(signal.SIGINT)
            output, _ = proc.communicate(timeout=30)
        finally:
            if proc.poll() is None:
                proc.kill()
        time.sleep(0.5)
        with lock:
            kinds = [kind for kind, _ in events]
            twists = [msg for kind, msg in events if kind == 'cmd_vel']
        self.assertIn('land', kinds, 'no land on shutdown; node output:\n' + output)
        self.assertTrue(twists and twists[-1].linear.x == 0 and twists[-1].angular.z == 0)


if __name__ == '__main__':
    rospy.init_node('drone_shutdown')
    rostest.rosrun('sk_tracking', 'drone_shutdown', DroneShutdownTest)
