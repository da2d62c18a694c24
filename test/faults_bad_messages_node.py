#!/usr/bin/env python3
"""rostest node: malformed Holistic messages are dropped by every consumer, logged once per
throttle period, no node ends, and the robot stops for want of valid gestures.

Consumers on ``H_Topic``, each its own process: the detector (-> robot control), the
CSV logger and the posture demo (in namespace ``demo``). The robot first drives on good
frames; then only malformed frames arrive (wrong H_Key length, NaN, infinity, an unknown
part, a part flagged absent with values, presence flags of the wrong length, every value
1e308, 1000, -5 or 0 with every part flagged present); then good frames again.
"""

import math
import os
import shutil
import signal
import sys
import tempfile
import time
import unittest

import rospy
import rostest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from cmd_vel_probe import TwistProbe, is_zero  # noqa: E402
from faults_replay_node import Node, RosoutWatcher, detector_args, go_frame, train_bundle, wait_until  # noqa: E402
from ros_helpers import messages_taken, wait_for  # noqa: E402

from sk_tracking.data import project
from sk_tracking.data import validation
from sk_tracking.msg import Gesture, Holistic  # noqa: E402

TIMEOUT_S = 0.5
MARGIN_S = 0.5
BAD_PHASE_S = 3.0   # shorter than the 5 s warning throttle: one warning per consumer
RATE_HZ = 30.0
BAD_STAMP_S = 7777  # marks malformed frames, so a gesture made from one is recognised
WARNING = 'dropping malformed Holistic message'


def malformed(kind):
    msg = go_frame(0, 'GO', rospy.Time(BAD_STAMP_S))
    if kind == 'short H_Key':
        msg.H_Key = msg.H_Key[:-4]
    elif kind == 'NaN':
        msg.H_Key = list(msg.H_Key)
        msg.H_Key[170] = math.nan
    elif kind == 'inf':
        msg.H_Key = list(msg.H_Key)
        msg.H_Key[171] = math.inf
    elif kind == 'unknown part':
        msg.parts = ['right_hand', 'tail', 'pose']
    elif kind == 'absent with values':
        msg.present = [False, False, False]
    elif kind == 'short present':
        msg.present = [False, True]
    elif kind.startswith('every value '):
        # Issue #17: finite but out of range (or a zero-filled part flagged present); without
        # the range check the detector classified these with p >= 0.9 and the robot drove.
        msg.H_Key = [float(kind[len('every value '):])] * len(msg.H_Key)
        msg.present = [True] * len(msg.parts)
    return msg


KINDS = ('short H_Key', 'NaN', 'inf', 'unknown part', 'absent with values', 'short present',
         'every value 1e308', 'every value 1000', 'every value -5', 'every value 0')


class BadMessagesTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.data_dir = d = tempfile.mkdtemp(prefix='sk_faults_bad_')
        actions = train_bundle(d)
        cls.nodes = {
            'robot_control': Node('robot_control.py', 'robot_control',
                                  ['_timeout_s:=%g' % TIMEOUT_S, '_linear_speed_mps:=0.3',
                                   '_max_linear_accel_mps2:=5.0'], d),
            'detector': Node('detector.py', 'detector', detector_args(d, actions), d),
            'listener': Node('listener.py', 'listener', ['_data_dir:=' + d, '_project:=bad'], d),
            'posture_control': Node('posture_control.py', 'posture_control',
                                    ['__ns:=demo', 'H_Topic:=/H_Topic'], d),
        }
        cls.watcher = RosoutWatcher()
        cls.cmd = TwistProbe(('cmd_vel',))
        cls.gestures = []
        cls.demo_gestures = []
        rospy.Subscriber('gesture', Gesture, cls.gestures.append, queue_size=1000)
        rospy.Subscriber('demo/gesture', Gesture, cls.demo_gestures.append, queue_size=1000)
        cls.pub = rospy.Publisher('H_Topic', Holistic, queue_size=100)
        for node in cls.nodes.values():
            node.start()

    @classmethod
    def tearDownClass(cls):
        for node in cls.nodes.values():
            node.stop()
        shutil.rmtree(cls.data_dir, ignore_errors=True)

    def send(self, make, seconds):
        """Publishes make(i) at RATE_HZ for ``seconds``; returns how many were sent."""
        n = 0
        t_end = time.monotonic() + seconds
        while time.monotonic() < t_end:
            self.pub.publish(make(n))
            n += 1
            time.sleep(1.0 / RATE_HZ)
        return n

    def assert_all_alive(self):
        for name, node in self.nodes.items():
            self.assertTrue(node.alive(), '%s ended:\n%s' % (name, node.output()[-3000:]))

    def test_malformed_messages_are_dropped_logged_once_and_the_robot_stops(self):
        self.assertTrue(wait_until(lambda: self.pub.get_num_connections() >= 3, 60.0),
                        'consumers never subscribed: %s' % {n: node.output()[-500:] for n, node in self.nodes.items()})
        time.sleep(0.5)  # subscriptions are set up; let the connections settle
        n_good = self.send(lambda i: go_frame(i, 'GO'), 1.5)
        self.assertIsNotNone(self.cmd.wait_for(lambda t: t.linear.x > 0.25, 'cmd_vel', 5.0), 'the robot never drove')
        self.assertEqual(self.watcher.matching('detector', WARNING), [])

        t_bad = time.monotonic()
        n_bad = self.send(lambda i: malformed(KINDS[i % len(KINDS)]), BAD_PHASE_S)
        self.assertGreater(n_bad, 30)
        zero = self.cmd.wait_for(is_zero, 'cmd_vel', 0.1, t_bad)
        self.assertIsNotNone(zero, 'the robot did not stop while only malformed frames arrived')
        self.assertLess(zero[0] - t_bad, TIMEOUT_S + MARGIN_S)
        moving = self.cmd.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', 0.1, zero[0] + 0.05)
        self.assertIsNone(moving, 'the robot drove again on malformed frames')
        self.assertEqual([g for g in self.gestures if g.header.stamp.secs == BAD_STAMP_S], [],
                         'the detector made a gesture from a malformed frame')
        self.assertEqual([g for g in self.demo_gestures if g.header.stamp.secs == BAD_STAMP_S], [],
                         'the posture demo made a gesture from a malformed frame')
        self.assert_all_alive()
        for node in ('detector', 'listener', 'posture_control'):
            found = wait_until(lambda: self.watcher.matching(node, WARNING), 2.0)
            self.assertTrue(found, '%s logged no warning about malformed frames' % node)
            self.assertEqual(len(self.watcher.matching(node, WARNING)), 1,
                             '%s must log once per throttle period, not per message' % node)

        # Good frames again: the same processes go on working.
        t_good = time.monotonic()
        n_good += self.send(lambda i: go_frame(i, 'GO'), 1.5)
        self.assertIsNotNone(self.cmd.wait_for(lambda t: t.linear.x > 0.25, 'cmd_vel', 5.0, t_good),
                             'the robot did not drive again on good frames')
        self.assert_all_alive()

        # The logger wrote the good frames only, as whole rows.
        listener = self.nodes['listener']
        # Every frame sent (good and malformed) must be in the logger before it stops; on
        # a busy machine a fixed pause was not always enough.
        n_sent = n_good + n_bad
        wait_for(lambda: messages_taken('/listener', self.pub.resolved_name), lambda n: n >= n_sent,
                 what='the logger to take in all %d frames' % n_sent)
        listener.proc.send_signal(signal.SIGINT)
        self.assertEqual(listener.proc.wait(20), 0, listener.output()[-2000:])
        csv_path, _ = project.project_paths(self.data_dir, 'bad')
        problems, n_rows = validation.validate(csv_path)
        self.assertEqual(problems, [])
        self.assertEqual(n_rows, n_good, 'rows written from malformed frames, or good ones lost')


if __name__ == '__main__':
    rospy.init_node('faults_bad_messages')
    rostest.rosrun('sk_tracking', 'faults_bad_messages', BadMessagesTest)
