#!/usr/bin/env python3
"""rostest node: a second robot_control never takes the first one down with it.

Node names are unique in ROS: a node that registers a name already in use replaces the
older node, which the master tells to shut down. The older robot control then stops,
sends its last zero and exits; it must not register again while doing so (each rospy log
line it wrote used to, and that in turn ended the newer node: both exited).
"""

import os
import signal
import subprocess
import sys
import threading
import time
import unittest

import rospkg
import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cmd_vel_probe import GestureSender, TwistProbe  # noqa: E402
from ros_helpers import DEADLINE_S, wait_for, wait_for_connections  # noqa: E402

SCRIPT = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts', 'robot_control.py')
STARTED = 'robot control: gesture ->'


class NodeProcess:
    """robot_control.py as a process; a thread keeps its output."""

    def __init__(self, name):
        self.proc = subprocess.Popen([sys.executable, SCRIPT, '__name:=' + name, '_cmd_vel_topics:=[cmd_vel]'],
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.lines = []
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self):
        for line in iter(self.proc.stdout.readline, ''):
            self.lines.append(line)

    def output(self):
        return ''.join(self.lines)

    def wait_started(self):
        wait_for(self.output, lambda out: STARTED in out or self.proc.poll() is not None, DEADLINE_S,
                 'robot control to start')
        if STARTED not in self.output():
            raise AssertionError('robot control ended at start:\n' + self.output()[-2000:])

    def alive(self):
        return self.proc.poll() is None

    def stop(self):
        if self.alive():
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=DEADLINE_S)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


class RobotControlNames(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.probe = TwistProbe(('cmd_vel',))
        cls.sender = GestureSender(rate_hz=20.0)

    def setUp(self):
        self.nodes = []

    def tearDown(self):
        self.sender.stop()
        for node in self.nodes:
            node.stop()

    def start(self, name):
        node = NodeProcess(name)
        self.nodes.append(node)
        node.wait_started()
        return node

    def assert_drives(self, what):
        after_s = time.monotonic()
        self.sender.start('GO', 'GO')
        hit = self.probe.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', DEADLINE_S, after_s)
        self.assertIsNotNone(hit, 'no Twist from %s' % what)
        self.sender.stop()

    def test_two_robot_controls_with_different_names_both_keep_running(self):
        first = self.start('rc_first')
        second = self.start('rc_second')
        wait_for_connections(self.sender.pub, n=2)
        self.assert_drives('the two nodes')
        self.assertTrue(first.alive(), first.output()[-2000:])
        self.assertTrue(second.alive(), second.output()[-2000:])

    def test_a_second_robot_control_with_the_same_name_replaces_the_first_and_keeps_running(self):
        older = self.start('rc_same')
        newer = self.start('rc_same')
        wait_for(older.alive, lambda alive: not alive, DEADLINE_S, 'the replaced node to exit')
        self.assertEqual(older.proc.returncode, 0, older.output()[-2000:])
        self.assertIn('new node registered with same name', older.output())
        # The replaced node's shutdown must not bounce back: the newer one drives on.
        wait_for_connections(self.sender.pub)
        self.assert_drives('the newer node')
        self.assertTrue(newer.alive(), 'the newer node ended too:\n' + newer.output()[-2000:])
        self.assertNotIn('new node registered with same name', newer.output())


if __name__ == '__main__':
    rospy.init_node('robot_control_names_test')
    rostest.rosrun('sk_tracking', 'robot_control_names', RobotControlNames)
