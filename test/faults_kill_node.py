#!/usr/bin/env python3
"""rostest node: killing a node of the running chain stops the robot; restarting it resumes.

The chain, each node its own process started here: landmark replay (the publisher's
stand-in) -> detector -> robot control -> simulator. With the robot driving, each node
in turn gets SIGKILL (no shutdown hook runs): the robot must stop within the timeout —
robot control's zero Twist when its input dies, the simulator's own cmd_vel timeout
(seen on /odom) when robot control itself dies — and starting the killed node again
must drive the robot again without touching the others.
"""

import os
import shutil
import signal
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from cmd_vel_probe import STOP_BOUND_S, TwistProbe, is_zero  # noqa: E402
from faults_replay_node import Node, detector_args, train_bundle, wait_until  # noqa: E402
from ros_helpers import DEADLINE_S  # noqa: E402

TIMEOUT_S = 0.5        # robot control's gesture timeout
SIM_TIMEOUT_S = 0.5    # the simulator's cmd_vel timeout
SPEED_MPS = 0.3
MOVING_MPS = 0.15      # odom speed that counts as driving
STOPPED_MPS = 0.02     # odom speed that counts as stopped
MARGIN_S = STOP_BOUND_S  # delivery and tick jitter on top of a timeout: generous, for a busy
                         # machine (these tests prove stops; make bench measures how fast)
RAMP_S = 2.0           # the simulated base's braking after its command becomes zero


class OdomProbe:
    def __init__(self):
        self.lock = threading.Lock()
        self.samples = []
        self.sub = rospy.Subscriber('odom', Odometry, self._on_odom, queue_size=100)

    def _on_odom(self, msg):
        with self.lock:
            self.samples.append((time.monotonic(), msg.twist.twist.linear.x))

    def first_after(self, t0, predicate):
        with self.lock:
            return next((t for t, v in self.samples if t >= t0 and predicate(v)), None)


class KillTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.data_dir = tempfile.mkdtemp(prefix='sk_faults_kill_')
        actions = train_bundle(cls.data_dir)
        d = cls.data_dir
        cls.nodes = {
            'simulator': Node('simulator.py', 'simulator', ['_cmd_timeout_s:=%g' % SIM_TIMEOUT_S, '_arm:=false'],
                              d),
            'robot_control': Node('robot_control.py', 'robot_control',
                                  ['_timeout_s:=%g' % TIMEOUT_S, '_linear_speed_mps:=%g' % SPEED_MPS,
                                   '_max_linear_accel_mps2:=5.0'], d),
            'detector': Node('detector.py', 'detector', detector_args(d, actions), d),
            'publisher': Node(os.path.join(HERE, 'faults_replay_node.py'), 'publisher', ['_rate_hz:=30'], d),
        }
        cls.cmd = TwistProbe(('cmd_vel',))
        cls.odom = OdomProbe()
        for node in cls.nodes.values():
            node.start()
        cls.latencies = {}

    @classmethod
    def tearDownClass(cls):
        for node in cls.nodes.values():
            node.stop()
        rospy.loginfo('faults_kill stop latencies (s): %s', cls.latencies)
        print('faults_kill stop latencies (s): %s' % cls.latencies)
        shutil.rmtree(cls.data_dir, ignore_errors=True)

    def assert_driving(self, after_s, timeout_s=30.0):
        for name, node in self.nodes.items():
            self.assertTrue(node.alive(), '%s ended:\n%s' % (name, node.output()[-3000:]))
        got = self.cmd.wait_for(lambda t: t.linear.x > 0.9 * SPEED_MPS, 'cmd_vel', timeout_s, after_s)
        self.assertIsNotNone(got, 'robot control never drove; detector log:\n%s'
                             % self.nodes['detector'].output()[-2000:])
        moving = wait_until(lambda: self.odom.first_after(after_s, lambda v: v > MOVING_MPS), timeout_s)
        self.assertIsNotNone(moving, 'the simulated base never moved')

    def kill_and_restart(self, victim):
        self.assert_driving(0.0, 60.0)
        others = {n: node.proc.pid for n, node in self.nodes.items() if n != victim}
        t_kill = time.monotonic()
        self.nodes[victim].kill(signal.SIGKILL)
        return t_kill, others

    def check_restart(self, victim, others):
        t_restart = time.monotonic()
        self.nodes[victim].start()
        self.assert_driving(t_restart)
        self.assertEqual(others, {n: node.proc.pid for n, node in self.nodes.items() if n != victim},
                         'the other nodes must not have been restarted')

    def check_stop_by_robot_control(self, victim):
        t_kill, others = self.kill_and_restart(victim)
        zero = self.cmd.wait_for(is_zero, 'cmd_vel', DEADLINE_S, t_kill)
        self.assertIsNotNone(zero, 'no zero Twist after the %s was killed' % victim)
        latency = zero[0] - t_kill
        self.latencies['%s cmd_vel zero' % victim] = round(latency, 3)
        self.assertLess(latency, TIMEOUT_S + MARGIN_S)
        stopped = wait_until(lambda: self.odom.first_after(zero[0], lambda v: abs(v) < STOPPED_MPS), DEADLINE_S)
        self.assertIsNotNone(stopped, 'the base kept moving after the zero Twist')
        self.latencies['%s odom stopped' % victim] = round(stopped - t_kill, 3)
        self.assertLess(stopped - zero[0], RAMP_S + MARGIN_S)
        self.check_restart(victim, others)

    def test_1_publisher_killed_stops_the_robot_and_restart_resumes(self):
        self.check_stop_by_robot_control('publisher')

    def test_2_detector_killed_stops_the_robot_and_restart_resumes(self):
        self.check_stop_by_robot_control('detector')

    def test_3_robot_control_killed_the_simulator_stops_the_base_and_restart_resumes(self):
        t_kill, others = self.kill_and_restart('robot_control')
        stopped = wait_until(lambda: self.odom.first_after(t_kill, lambda v: abs(v) < STOPPED_MPS), DEADLINE_S)
        self.assertIsNotNone(stopped, 'the base kept moving after robot control was killed')
        latency = stopped - t_kill
        self.latencies['robot_control odom stopped'] = round(latency, 3)
        self.assertLess(latency, SIM_TIMEOUT_S + MARGIN_S + RAMP_S)
        self.check_restart('robot_control', others)


if __name__ == '__main__':
    rospy.init_node('faults_kill')
    rostest.rosrun('sk_tracking', 'faults_kill', KillTest)
