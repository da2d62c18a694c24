#!/usr/bin/env python3
"""rostest node (issue #21): nothing moves without a person.

Set-up, on real media: ``record`` labels two spans of the registry video (MediaPipe pose),
``train`` fits a bundle on those frames, and this node starts ``detector.py`` and
``robot_control.py`` (each its own process). Every class of the bundle maps to an action
that moves the base, so *any* classification of a frame drives it.

1. Holistic frames where nobody was found — every part flagged absent, the pose flagged
   present with every landmark in one point, the pose flagged present but zero-filled —
   give no non-zero Twist on ``cmd_vel``: robot control takes every gesture the
   detector published for them, then stays still for a bounded time.
2. A real person's frame (a pose row recorded from the video) drives the base, so the
   chain is live and test 1 could have failed.
3. Nobody again: the base stops and stays stopped while nobody is in view.
"""

import csv
import os
import shutil
import sys
import tempfile
import time
import unittest

import numpy as np
import rospy
import rostest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from cmd_vel_probe import STOP_BOUND_S, TwistProbe, is_zero  # noqa: E402
from faults_replay_node import Node  # noqa: E402
from media import registry  # noqa: E402
from ros_helpers import (DEADLINE_S, Collector, messages_taken, publish_taken, wait_for,  # noqa: E402
                         wait_for_connections)

from sk_tracking import cli  # noqa: E402
from sk_tracking.msg import Gesture, Holistic  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402

DEMO = 'sports2d_demo.mp4'
LAYOUT = Layout(('pose',))
MODEL = 'nobody'
# Both classes move the base: whatever the model makes of a frame, a class means motion.
ACTIONS_YAML = 'mapping:\n  GO: {action: GO, min_probability: 0.5}\n  STOP: {action: LEFT, min_probability: 0.5}\n'
FRAMES_PER_KIND = 20   # nobody frames of each kind per phase
QUIET_S = 1.5          # the bounded "stays still" wait after robot control took every gesture


def holistic(values, present, seq):
    msg = Holistic()
    msg.header.seq = seq
    msg.header.stamp = rospy.Time.now()
    msg.header.frame_id = 'camera'
    msg.parts, msg.present = list(LAYOUT.parts), list(present)
    msg.H_Key = [float(v) for v in values]
    msg.Name = ''
    msg.width, msg.height = 640, 480
    return msg


def nobody_frames():
    """(kind, values, present, reaches the detector's model) of the frames without a person."""
    one_point = np.tile([0.5, 0.4, 0.0, 0.9], (33, 1)).ravel()
    zeros = np.zeros(LAYOUT.n_values)
    return [('absent', zeros, [False], True),
            ('one point', one_point, [True], True),
            ('zero-filled, flagged present', zeros, [True], False)]  # the reader drops it


def moving(twist):
    return not is_zero(twist)


class NobodyNoMotion(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('nobody_no_motion_test')
        cls.data_dir = tempfile.mkdtemp(prefix='sk_nobody_')
        cls.nodes = []
        try:
            cls.set_up()
        except BaseException:
            cls.tearDownClass()  # unittest skips it when set-up fails: no node or folder left behind
            raise

    @classmethod
    def set_up(cls):
        d = cls.data_dir
        labels = os.path.join(d, 'labels.csv')
        with open(labels, 'w') as f:
            f.write('start_s,end_s,class\n0,1.5,GO\n4,6,STOP\n')
        assert cli.main(['record', '--source', registry(DEMO), '--solution', 'pose', '--labels', labels,
                         '--project', 'nb', '--data-dir', d]) == 0
        assert cli.main(['train', '--csv', os.path.join(d, 'nb.csv'), '--data-dir', d,
                         '--out', os.path.join('models', MODEL), '--algorithms', 'lr', '--no-progress']) == 0
        with open(os.path.join(d, 'nb.csv'), newline='') as f:
            rows = [r for r in csv.reader(f)][1:]
        go = [r for r in rows if r[0] == 'GO']
        cls.person = np.array([float(v) for v in go[len(go) // 2][1:]])  # a real pose of the GO span
        actions = os.path.join(d, 'actions.yaml')
        with open(actions, 'w') as f:
            f.write(ACTIONS_YAML)
        cls.nodes = [
            Node('robot_control.py', 'robot_control', ['_timeout_s:=0.5'], d),
            Node('detector.py', 'detector', ['_model:=' + MODEL, '_data_dir:=' + d, '_actions:=' + actions,
                                             '_threshold:=0.5', '_smoothing_frames:=1'], d),
        ]
        cls.twists = TwistProbe(('cmd_vel',))
        cls.gestures = Collector('gesture', Gesture)
        cls.pub = rospy.Publisher('H_Topic', Holistic, queue_size=10)
        cls.seq = 0
        for node in cls.nodes:
            node.start()
        wait_for(lambda: [n.name for n in cls.nodes if not n.alive()] or cls.pub.get_num_connections(),
                 lambda got: not isinstance(got, list) and got >= 1, DEADLINE_S,
                 'the detector subscribed to H_Topic (a list names dead nodes)')
        wait_for_connections(cls.twists.subscribers[0])
        wait_for_connections(cls.gestures.sub)

        def warm_up():  # a gesture sent before robot control connected to the detector is lost
            cls.seq += 1
            publish_taken(cls.pub, holistic(np.zeros(LAYOUT.n_values), [False], cls.seq), '/detector')
            return messages_taken('/robot_control', '/gesture')
        wait_for(warm_up, lambda n: n >= 1, DEADLINE_S, 'robot control to take a gesture from the detector')

    @classmethod
    def tearDownClass(cls):
        for node in cls.nodes:
            if node.proc is None:
                continue
            node.stop()
            print('--- %s (exit %s) ---\n%s' % (node.name, node.proc.returncode, node.output()[-3000:]))
        shutil.rmtree(cls.data_dir, ignore_errors=True)

    def send(self, values, present):
        self.__class__.seq += 1
        publish_taken(self.pub, holistic(values, present, self.seq), '/detector')

    def feed_nobody(self):
        """Sends every kind of nobody frame; waits until robot control took each gesture they gave."""
        taken_before = messages_taken('/robot_control', '/gesture')
        gestures_before = len(self.gestures.messages())
        expected = 0
        for _ in range(FRAMES_PER_KIND):
            for _kind, values, present, reaches in nobody_frames():
                self.send(values, present)
                expected += reaches
        got = self.gestures.wait_for(lambda msgs: len(msgs) >= gestures_before + expected,
                                     '%d gestures for the nobody frames' % expected)
        wait_for(lambda: messages_taken('/robot_control', '/gesture'), lambda n: n >= taken_before + expected,
                 what='robot control to take the %d gestures' % expected)
        return sorted({(m.name, m.action) for m in got[gestures_before:]})

    def assert_still_since(self, since_s, what):
        """No non-zero Twist on cmd_vel from ``since_s`` on, over a bounded quiet wait."""
        hit = self.twists.wait_for(moving, 'cmd_vel', QUIET_S, after_s=since_s)
        self.assertIsNone(hit, 'the base moved (%s) %s' % (hit and hit[1], what))
        moved = [t for s, t in self.twists.messages('cmd_vel') if s >= since_s and moving(t)]
        self.assertEqual(moved, [], what)

    def test_1_nobody_in_view_never_moves_the_base(self):
        start_s = time.monotonic()
        names = self.feed_nobody()
        self.assert_still_since(start_s, 'while nobody was in view (gestures: %s)' % names)
        self.assertEqual([t for _, t in self.twists.messages('cmd_vel') if moving(t)], [])
        self.assertEqual(names, [('', '')], 'the detector gave a class to a frame without a person')

    def test_2_a_person_drives_the_base(self):
        start_s = time.monotonic()
        deadline = start_s + DEADLINE_S
        hit = None
        while hit is None and time.monotonic() < deadline:
            self.send(self.person, [True])
            hit = self.twists.wait_for(moving, 'cmd_vel', 0.05, after_s=start_s)
        self.assertIsNotNone(hit, 'a real person\'s pose never drove the base; gestures: %s'
                             % [(m.name, m.action) for m in self.gestures.messages()[-5:]])

    def test_3_when_the_person_leaves_the_base_stops_and_stays_stopped(self):
        left_s = time.monotonic()
        self.send(nobody_frames()[0][1], [False])
        stop = self.twists.wait_for(is_zero, 'cmd_vel', STOP_BOUND_S, after_s=left_s)
        self.assertIsNotNone(stop, 'no zero Twist after the person left')
        names = self.feed_nobody()
        self.assert_still_since(stop[0], 'after the person left (gestures: %s)' % names)
        self.assertEqual(names, [('', '')], 'the detector gave a class to a frame without a person')


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'nobody_no_motion', NobodyNoMotion)
