#!/usr/bin/env python3
"""rostest node: the operator publisher in video time gives the same claim and ids on a busy machine.

The publisher replays test/operator_video_time_performance.yaml (the registry video's
first 3.3 s: the man on the box raises both arms, the woman walks in) in video time,
twice: once as the machine is, once beside two busy loops (``while :; do :; done``,
started here and killed after). This node acknowledges every H_Topic message (the
publisher's ``sync_topics``), so no frame goes out before it is listening, and records
every frame's TrackedPeople. Both runs must give the same claim frame (a 0.4 s hold of
both arms up), the same operator and the same ids in every frame: the hold and the
timeouts count video time, not the machine's.
"""

import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from std_msgs.msg import Header

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from faults_replay_node import Node  # noqa: E402
from ros_helpers import wait_for  # noqa: E402

from sk_tracking.msg import Holistic, TrackedPeople  # noqa: E402
from sk_tracking.people.hri import PREFIX_LETTERS  # noqa: E402

PERFORMANCE = os.path.join(HERE, 'operator_video_time_performance.yaml')
FRAMES = 99
FPS = 30.0
CLOCK_START_S = 1.0
RUN_DEADLINE_S = 900.0  # wall seconds for one replay on a loaded 2-core machine


def frame_of(stamp):
    return int(round((stamp.to_sec() - CLOCK_START_S) * FPS))


class Recorder:
    """Acknowledges H_Topic and keeps every frame's people (frame index -> (operator, ids)).

    Ids are kept without their run's random prefix (REP 155 ids differ between runs by
    design: ``kqzra1`` in one, ``bwxte1`` in the next); the prefixes seen are in ``prefixes``.
    """

    def __init__(self):
        self.lock = threading.Lock()
        self.frames = {}
        self.prefixes = set()
        self.ack = rospy.Publisher('operator_test/ack', Header, queue_size=100)
        rospy.Subscriber('H_Topic', Holistic, self._on_holistic, queue_size=1000)
        rospy.Subscriber('tracked_people', TrackedPeople, self._on_people, queue_size=1000)

    def _on_holistic(self, msg):
        self.ack.publish(msg.header)

    def _on_people(self, msg):
        index = frame_of(msg.header.stamp)
        if 0 <= index < FRAMES:
            with self.lock:
                self.prefixes.update(p.id[:PREFIX_LETTERS] for p in msg.people)
                self.frames[index] = (msg.operator_id[PREFIX_LETTERS:],
                                      tuple(sorted((p.id[PREFIX_LETTERS:], p.visible) for p in msg.people)))

    def take(self):
        with self.lock:
            frames, self.frames = self.frames, {}
            prefixes, self.prefixes = self.prefixes, set()
        return frames, prefixes


def busy_loops(n=2):
    return [subprocess.Popen(['bash', '-c', 'while :; do :; done'], start_new_session=True) for _ in range(n)]


class OperatorVideoTimeTest(unittest.TestCase):

    prefixes = {}  # run name -> the id prefixes its TrackedPeople carried

    def run_publisher(self, recorder, log_dir, name):
        node = Node('operator_publisher.py', 'mediapipe', [
            '_source:=performance:%s' % PERFORMANCE, '_solution:=pose', '_video_time:=true',
            '_sync_topics:=operator_test/ack', '_sync_timeout_s:=120', '_claim_duration_s:=0.4',
            '_lost_timeout_s:=2.0', '_publish_markers:=false', '_publish_tf:=false'], log_dir)
        node.log_path = os.path.join(log_dir, name + '.log')
        started = time.monotonic()
        node.start()
        try:
            wait_for(lambda: node.proc.poll(), lambda code: code is not None, RUN_DEADLINE_S,
                     'the publisher (%s) to finish the replay' % name)
            self.assertEqual(node.proc.returncode, 0, 'publisher %s failed: see %s' % (name, node.log_path))
            frames = wait_for(lambda: dict(recorder.frames), lambda f: len(f) == FRAMES, 30.0,
                              'TrackedPeople of all %d frames (%s)' % (FRAMES, name))
        finally:
            node.stop()
        self.prefixes[name] = recorder.take()[1]
        return frames, time.monotonic() - started

    def test_same_claim_frame_and_ids_idle_and_busy(self):
        recorder = Recorder()
        log_dir = tempfile.mkdtemp(prefix='sk_operator_video_time_')
        idle, idle_s = self.run_publisher(recorder, log_dir, 'idle')
        loops = busy_loops()
        try:
            busy, busy_s = self.run_publisher(recorder, log_dir, 'busy')
            self.assertTrue(all(p.poll() is None for p in loops), 'the busy loops did not run throughout')
        finally:
            for p in loops:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        rospy.loginfo('replays: idle %.1f s, beside two busy loops %.1f s (wall)', idle_s, busy_s)

        def claim(frames):
            return next((i for i in range(FRAMES) if frames[i][0]), None)

        self.assertIsNotNone(claim(idle), 'nobody claimed control (both arms up, 0.4 s)')
        self.assertEqual((claim(busy), busy[claim(busy)][0] if claim(busy) is not None else None),
                         (claim(idle), idle[claim(idle)][0]), 'claim frame and operator differ on a busy machine')
        differ = [i for i in range(FRAMES) if idle[i] != busy[i]]
        self.assertEqual(differ, [], 'ids or operator differ on a busy machine at frames %s: idle %s, busy %s'
                         % (differ[:5], [idle[i] for i in differ[:2]], [busy[i] for i in differ[:2]]))
        self.assertTrue(20 <= claim(idle) <= 40, 'claimed at frame %d, not while his arms are up' % claim(idle))
        ids = {pid for _, people in idle.values() for pid, _ in people}
        self.assertEqual(ids, {'1', '2'}, 'two people, one id each')
        self.assertEqual((len(self.prefixes['idle']), len(self.prefixes['busy'])), (1, 1), self.prefixes)
        self.assertNotEqual(self.prefixes['idle'], self.prefixes['busy'], 'the two runs gave the same ids')


if __name__ == '__main__':
    rospy.init_node('operator_video_time_test')
    rostest.rosrun('sk_tracking', 'operator_video_time', OperatorVideoTimeTest, sys.argv)
