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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ros_helpers import wait_for  # noqa: E402

from sk_tracking.msg import Holistic  # noqa: E402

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
        land_sub = rospy.Subscriber('shutdown_case/land', Empty, record('land'), queue_size=10)
        landmarks = rospy.Publisher('shutdown_case/H_Topic', Holistic, queue_size=1)
        cmd_sub = rospy.Subscriber('shutdown_case/drone/cmd_vel', Twist, record('cmd_vel'), queue_size=10)
        proc = subprocess.Popen([sys.executable, SCRIPT, '__name:=drone_control_shutdown',
                                 '__ns:=/shutdown_case'], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True)
        try:
            # Wait until the node is up: its cmd_vel and land publishers are connected to us
            # (it is silent before the first motion; land goes out only at shutdown), and it
            # subscribes to H_Topic, which it does once its shutdown hook is in place.
            def came_up():
                return (cmd_sub.get_num_connections() > 0, land_sub.get_num_connections() > 0,
                        landmarks.get_num_connections() > 0)
            wait_for(came_up, all, timeout_s=40, what='drone_control up (cmd_vel, land and H_Topic connected)')
            with lock:
                self.assertFalse(any(kind == 'land' for kind, _ in events), 'landed before shutdown')
                events.clear()
            proc.send_signal(signal.SIGINT)
            output, _ = proc.communicate(timeout=30)
        finally:
            if proc.poll() is None:
                proc.kill()
        # Published before the node exited, still in flight: wait for them, not a fixed time.
        def received():
            with lock:
                return [kind for kind, _ in events], [msg for kind, msg in events if kind == 'cmd_vel']
        kinds, twists = wait_for(received, lambda got: 'land' in got[0] and got[1],
                                 what='land and a Twist after SIGINT; node output:\n' + output)
        self.assertTrue(twists[-1].linear.x == 0 and twists[-1].angular.z == 0, twists[-1])

if __name__ == '__main__':
    rospy.init_node('drone_shutdown')
    rostest.rosrun('sk_tracking', 'drone_shutdown', DroneShutdownTest)
