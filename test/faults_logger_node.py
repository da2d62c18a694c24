#!/usr/bin/env python3
"""rostest node: the CSV logger under SIGKILL and on a full disk.

SIGKILL mid-recording: no handler runs, so only rows flushed before the kill survive; at
most the last flush period (1 s) of rows may be lost, the kept rows are a gap-free prefix
of what was sent, and the file still validates and loads for training.

Disk full: the data directory is a 64 KiB tmpfs mounted here (root needed; skipped with
the reason otherwise). The logger must end with exit code 1 and one clear error naming
the device error, leaving only whole rows that agree with the metadata.
"""

import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from faults_replay_node import Node, go_frame, wait_until  # noqa: E402
from ros_helpers import DEADLINE_S, wait_for  # noqa: E402

from sk_tracking.data import dataset  # noqa: E402
from sk_tracking.data import project as projects
from sk_tracking.data import validation
from sk_tracking.data.dataset import read_dataset  # noqa: E402
from sk_tracking.msg import Holistic  # noqa: E402

RATE_HZ = 30.0
FLUSH_S = 1.0
SEQ_INDEX = 168  # H_Key index of the first pose x: carries the frame number in the rows
SLACK_S = 5.0    # delivery and timer jitter on top of the flush period: generous, for a busy machine


def numbered_frame(seq):
    msg = go_frame(seq, 'GO')
    msg.H_Key = list(msg.H_Key)
    msg.H_Key[SEQ_INDEX] = 0.1 + seq * 1e-5
    return msg


def frame_number(row):
    return int(round((float(row[1 + SEQ_INDEX]) - 0.1) / 1e-5))


class LoggerFaultsTest(unittest.TestCase):

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='sk_faults_logger_')
        self.mounted = None
        self.node = None
        self.pub = rospy.Publisher('H_Topic', Holistic, queue_size=100)

    def tearDown(self):
        if self.node is not None:
            self.node.kill()
        self.pub.unregister()
        if self.mounted:
            subprocess.run(['umount', '-l', self.mounted], check=False)
        shutil.rmtree(self.dir, ignore_errors=True)

    def start_listener(self, data_dir, flush_s=FLUSH_S):
        self.node = Node('listener.py', 'listener', ['_data_dir:=' + data_dir, '_project:=take',
                                                     '_flush_period_s:=%g' % flush_s], self.dir).start()
        self.assertTrue(wait_until(lambda: self.pub.get_num_connections() > 0 or not self.node.alive(), DEADLINE_S))
        self.assertTrue(self.node.alive(), self.node.output())

    def run_refused_listener(self, data_dir, project):
        """Starts the logger with a project it must refuse; returns (exit code, output)."""
        self.node = Node('listener.py', 'listener_refused', ['_data_dir:=' + data_dir, '_project:=' + project],
                         self.dir).start()
        self.assertTrue(wait_until(lambda: not self.node.alive(), 30.0), 'the logger did not refuse its project')
        # It ended before subscribing: nobody ever took our frames.
        self.assertEqual(self.pub.get_num_connections(), 0)
        return self.node.proc.returncode, self.node.output()

    def test_unwritable_project_files_end_the_logger_at_start_with_one_error(self):
        data = os.path.join(self.dir, 'data')
        os.makedirs(os.path.join(data, 'folder.csv'))
        victim = os.path.join(self.dir, 'victim.csv')
        with open(victim, 'w') as f:
            f.write('keep\n')
        os.symlink(victim, os.path.join(data, 'link.csv'))
        not_a_dir = os.path.join(self.dir, 'a_file')
        open(not_a_dir, 'w').close()
        cases = [(data, 'p' * 300, 'parameter project: project name of 300 characters'),
                 (data, 'folder', 'parameter project: .*folder.csv is a folder'),
                 (data, 'link', 'parameter project: .*outside the data directory'),
                 (not_a_dir, 'take', 'parameter data_dir: .*is not a folder')]
        for data_dir, project, pattern in cases:
            code, output = self.run_refused_listener(data_dir, project)
            self.assertEqual(code, 2, output)
            self.assertRegex(output, pattern)
            self.assertNotIn('Traceback', output)
            self.assertEqual(output.count('[FATAL]'), 1, output)
            os.remove(self.node.log_path)
        with open(victim) as f:
            self.assertEqual(f.read(), 'keep\n')

    def test_sigkill_mid_recording_loses_at_most_the_last_second(self):
        self.start_listener(self.dir)
        csv_path, _ = projects.project_paths(self.dir, 'take')
        sent = []
        flushes = []  # the CSV's size each time it grew while the logger ran

        def recording():
            """Sends one frame; returns how often the CSV has grown so far."""
            sent.append(time.monotonic())
            self.pub.publish(numbered_frame(len(sent) - 1))
            size = os.path.getsize(csv_path) if os.path.exists(csv_path) else 0
            if size > (flushes[-1] if flushes else 0):
                flushes.append(size)
            return len(flushes)
        # Record until the file has grown three times while running (header, then two
        # periodic flushes of rows), whatever the machine's speed; then SIGKILL mid-stream.
        wait_for(recording, lambda n: n >= 3, what='three flushes of the CSV while recording (flushes)',
                 period_s=1.0 / RATE_HZ)
        for _ in range(int(RATE_HZ // 2)):  # half a second more, unflushed
            recording()
            time.sleep(1.0 / RATE_HZ)
        t_kill = time.monotonic()
        self.node.kill(signal.SIGKILL)
        self.assertEqual(self.node.proc.returncode, -signal.SIGKILL)
        problems, n_rows = validation.validate(csv_path)
        self.assertTrue(all(p.message == dataset.PARTIAL_LINE for p in problems), problems)
        import csv
        with open(csv_path, newline='') as f:
            rows = [r for r in csv.reader(f)][1:]
        numbers = [frame_number(r) for r in rows if len(r) > SEQ_INDEX + 1]
        self.assertEqual(numbers, list(range(len(numbers))), 'the kept rows must be a gap-free prefix')
        self.assertGreater(len(numbers), 0, 'nothing was kept')
        lost = sent[len(numbers):]
        print('SIGKILL: %d frames sent, %d rows kept, %d lost (%.2f s)'
              % (len(sent), len(numbers), len(lost), t_kill - lost[0] if lost else 0.0))
        if lost:
            self.assertLess(t_kill - lost[0], FLUSH_S + SLACK_S,
                            '%d rows lost, sent from %.2f s before the kill' % (len(lost), t_kill - lost[0]))
        data = read_dataset(csv_path)  # the trainer reads what is left
        self.assertEqual(len(data.y), n_rows)

    def test_disk_full_ends_the_logger_with_one_clear_error_and_whole_rows(self):
        mount_point = os.path.join(self.dir, 'tiny')
        os.makedirs(mount_point)
        out = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=64k', 'tmpfs', mount_point],
                             capture_output=True, text=True)
        if out.returncode != 0:
            self.skipTest('cannot mount a tmpfs (%s): the disk-full case needs root' % out.stderr.strip())
        self.mounted = mount_point
        # A row is ~3 KB: flush every 0.25 s so that some flushes fit before the disk fills.
        self.start_listener(mount_point, flush_s=0.25)
        n = 0
        t_start = time.monotonic()
        while self.node.alive() and time.monotonic() - t_start < 30.0:
            self.pub.publish(numbered_frame(n))
            n += 1
            time.sleep(1.0 / RATE_HZ)
        self.assertFalse(self.node.alive(), 'the logger kept running on a full disk')
        self.assertEqual(self.node.proc.returncode, 1, self.node.output()[-2000:])
        output = self.node.output()
        self.assertIn('No space left on device', output)
        self.assertEqual(output.count('cannot write rows'), 1, output[-3000:])
        csv_path, _ = projects.project_paths(mount_point, 'take')
        problems, n_rows = validation.validate(csv_path)
        self.assertEqual(problems, [], 'corrupt rows or metadata after disk full')
        self.assertGreater(n_rows, 0)
        print('disk full: %d frames sent, %d whole rows kept, exit after %.1f s'
              % (n, n_rows, time.monotonic() - t_start))


if __name__ == '__main__':
    rospy.init_node('faults_logger')
    rostest.rosrun('sk_tracking', 'faults_logger', LoggerFaultsTest)
