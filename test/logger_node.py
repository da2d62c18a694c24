#!/usr/bin/env python3
"""rostest node for the CSV logger (``listener``): publishes labelled Holistic messages fast
and checks the rows in the project file.

Private parameters: ``mode`` (``signal``, ``flush``, ``mismatch``, ``bad_param``,
``allow_outside``: this node starts the listener itself, after making the project file a
symlink out of the data directory; ``bag``: ``bag_recorder.py`` records H_Topic),
``signal`` (SIGINT or SIGTERM, for mode ``signal``), ``n_rows``, ``data_dir``, ``project``.
The listener under test runs with ``required_parts: right_hand``.
"""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest
import xmlrpc.client

import rosgraph
import rospkg
import rospy
import rostest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ros_helpers import RosoutLog, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.msg import Holistic  # noqa: E402
from sk_tracking.perception.layout import PART_SIZES, Layout  # noqa: E402

LAYOUT = Layout(('right_hand', 'left_hand', 'pose'))
CLASSES = ('GO', 'STOP', 'LEFT')
#: The listener logs "N rows written" every this many rows: the signal tests wait for that
#: line to know every row was received before they stop the node.
LOG_EVERY_ROWS = 500


def value(index, k):
    """Value k of row ``index``: distinct, exactly representable, and inside the ranges a
    real detection has (the listener drops frames outside them), for index < 1024; the
    landmarks of a part lie 1/256 apart, since a part whose landmarks all sit in one
    point is nobody and never written. Value 0 is ``index / 2048``."""
    return (1024 * index + k) / 2.0 ** 21 + (k // 4) / 256.0


def message(index, name, present=(True, True, True), n_values=None):
    msg = Holistic()
    msg.header.stamp = rospy.Time.now()
    msg.parts = list(LAYOUT.parts)
    msg.present = list(present)
    h_key = [value(index, k) for k in range(n_values or LAYOUT.n_values)]
    if n_values is None:  # an absent part is zero-filled, as the publisher sends it
        start = 0
        for part, here in zip(LAYOUT.parts, present):
            size = PART_SIZES[part] * 4
            if not here:
                h_key[start:start + size] = [0.0] * size
            start += size
    msg.H_Key = h_key
    msg.Name = name
    msg.width, msg.height = 640, 480
    return msg


def listener_pid():
    uri = rosgraph.Master('/logger_test').lookupNode('/listener')
    code, _, pid = xmlrpc.client.ServerProxy(uri).getPid('/logger_test')
    assert code == 1
    return pid


def is_running(pid):
    try:
        with open('/proc/%d/status' % pid) as f:
            return not any(line.startswith('State:') and 'Z' in line.split()[1] for line in f)
    except FileNotFoundError:
        return False


def wait_exit(pid, timeout_s=20.0):
    deadline = time.monotonic() + timeout_s
    while is_running(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    return not is_running(pid)


def read_rows(path):
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def flushed_state(csv_path, json_path):
    """(data rows in the CSV, rows the metadata accounts for); (0, 0) before the first flush.

    A flush writes the CSV rows first and the metadata (atomically) after, so once the
    metadata counts every row, every row is in the CSV too.
    """
    try:
        with open(csv_path, newline='') as f:
            n_csv = max(sum(1 for _ in csv.reader(f)) - 1, 0)
        with open(json_path) as f:
            n_meta = json.load(f)['sources'][0]['n_rows']
    except (OSError, ValueError, KeyError, IndexError):
        return 0, 0
    return n_csv, n_meta


class LoggerTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('logger_test')
        cls.mode = rospy.get_param('~mode', 'signal')
        cls.n_rows = int(rospy.get_param('~n_rows', 1000))
        cls.data_dir = rospy.get_param('~data_dir')
        cls.project = rospy.get_param('~project', 'test')
        cls.csv_path = os.path.join(cls.data_dir, cls.project + '.csv')
        cls.json_path = os.path.join(cls.data_dir, cls.project + '.json')
        cls.pub = rospy.Publisher('H_Topic', Holistic, queue_size=4 * cls.n_rows + 100)
        cls.log = RosoutLog()

    @classmethod
    def tearDownClass(cls):
        try:  # stop a listener still running before its folder goes
            pid = listener_pid()
            os.kill(pid, signal.SIGINT)
            wait_exit(pid)
        except Exception:  # already gone: nothing to stop
            pass
        shutil.rmtree(cls.data_dir, ignore_errors=True)
        shutil.rmtree(cls.data_dir + '_elsewhere', ignore_errors=True)

    def wait_for_listener(self):
        wait_for_connections(self.pub)

    def publish_burst(self):
        """n_rows labelled rows among unlabelled, part-missing and malformed messages."""
        self.assertLess(self.n_rows, 1024, 'value() encodes rows below 1024 only')
        expected = []
        for i in range(self.n_rows):
            name = CLASSES[i % len(CLASSES)]
            self.pub.publish(message(i, name))
            expected.append((i, name))
            if i % 10 == 0:
                self.pub.publish(message(i, ''))                                   # unlabelled
                self.pub.publish(message(i, 'GO', present=(False, True, True)))    # right hand missing
                self.pub.publish(message(i, 'GO', n_values=LAYOUT.n_values - 4))   # malformed
        return expected

    def check_rows(self, expected):
        header, rows = read_rows(self.csv_path)
        self.assertEqual(header, LAYOUT.csv_header())
        self.assertEqual(len(rows), len(expected))
        for row, (i, name) in zip(rows, expected):
            self.assertEqual(row[0], name)
            self.assertEqual(float(row[1]), value(i, 0))
        self.assertEqual([float(v) for v in rows[-1][1:]], message(expected[-1][0], '').H_Key)
        with open(os.path.join(self.data_dir, self.project + '.json')) as f:
            meta = json.load(f)
        counts = {c: sum(1 for _, n in expected if n == c) for c in CLASSES}
        self.assertEqual(meta['classes'], counts)
        self.assertEqual(meta['sources'][0]['n_rows'], len(expected))

    def test_logger(self):
        getattr(self, 'run_' + self.mode)()

    def run_signal(self):
        """Every received row is in the file after SIGINT or SIGTERM (flush_period_s 1 s)."""
        sig = getattr(signal, rospy.get_param('~signal'))
        self.assertEqual(self.n_rows % LOG_EVERY_ROWS, 0, 'n_rows must be a multiple of %d' % LOG_EVERY_ROWS)
        self.wait_for_listener()
        self.log.wait_connected('/listener')
        pid = listener_pid()
        expected = self.publish_burst()
        # Every row received (its log line says so); the rows since the last flush (1 s at
        # most: the logger refuses a longer period) sit in the buffer, and the shutdown flush
        # writes them. That close() flushes the buffer is test_dataset.py's, on a fake clock.
        self.log.wait_for_line('/listener', '%d rows written' % self.n_rows)
        os.kill(pid, sig)
        self.assertTrue(wait_exit(pid), 'the listener did not exit after %s' % sig.name)
        self.check_rows(expected)

    def run_flush(self):
        """With a 1 s flush period, every row reaches the file while the node keeps running."""
        self.wait_for_listener()
        pid = listener_pid()
        expected = self.publish_burst()
        # No new message arrives after the burst: only the periodic flush can write the tail.
        wait_for(lambda: flushed_state(self.csv_path, self.json_path),
                 lambda got: got == (len(expected), len(expected)),
                 what='%d rows in the CSV and its metadata (csv rows, metadata rows)' % len(expected))
        self.assertTrue(is_running(pid))
        self.check_rows(expected)

    def run_mismatch(self):
        """An existing file of another layout is refused, left untouched, and the node ends."""
        os.makedirs(self.data_dir, exist_ok=True)
        other = Layout(('pose',))
        content = ','.join(other.csv_header()) + '\nUP,' + ','.join(['0.5'] * other.n_values) + '\n'
        with open(self.csv_path, 'w') as f:
            f.write(content)
        self.wait_for_listener()
        pid = listener_pid()
        for i in range(20):
            self.pub.publish(message(i, 'GO'))
        self.assertTrue(wait_exit(pid), 'the listener kept running on a mismatching file')
        with open(self.csv_path) as f:
            self.assertEqual(f.read(), content)
        self.assertFalse(os.path.exists(os.path.join(self.data_dir, self.project + '.json')))

    def listener_command(self, *params):
        # The script itself, not rosrun: rosrun's search trips over the workspace symlink.
        script = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts', 'listener.py')
        return [sys.executable, script, '__name:=outside_listener', '_data_dir:=' + self.data_dir,
                '_project:=' + self.project, '_required_parts:=right_hand', '_flush_period_s:=1.0'] + list(params)

    def run_allow_outside(self):
        """<project>.csv a symlink out of data_dir: refused (exit 2, naming the parameter to
        allow it) by default; with allow_outside_data_dir the rows go through the link and
        the metadata stays in data_dir."""
        elsewhere = self.data_dir + '_elsewhere'
        os.makedirs(self.data_dir, exist_ok=True)
        os.makedirs(elsewhere, exist_ok=True)
        target = os.path.join(elsewhere, 'take.csv')
        os.symlink(target, self.csv_path)
        proc = subprocess.run(self.listener_command(), stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                              timeout=60, universal_newlines=True)
        self.assertEqual(proc.returncode, 2, proc.stdout)
        self.assertIn('outside the data directory', proc.stdout)
        self.assertIn('allow_outside_data_dir', proc.stdout)
        self.assertEqual(os.listdir(elsewhere), [])
        listener = subprocess.Popen(self.listener_command('_allow_outside_data_dir:=true'))
        try:
            self.wait_for_listener()
            expected = self.publish_burst()
            wait_for(lambda: flushed_state(self.csv_path, self.json_path),
                     lambda got: got == (len(expected), len(expected)),
                     what='%d rows through the link and in the metadata (csv rows, metadata rows)'
                          % len(expected))
            listener.send_signal(signal.SIGINT)
            self.assertEqual(listener.wait(timeout=30), 0)
        finally:
            if listener.poll() is None:
                listener.kill()
                listener.wait()
        self.check_rows(expected)
        self.assertTrue(os.path.islink(self.csv_path))
        self.assertEqual(os.listdir(elsewhere), ['take.csv'])  # no metadata beside the target

    def run_bag(self):
        """bag_recorder.py (rosbag record behind the name check) records into data_dir."""
        import glob
        wait_for_connections(self.pub)
        for i in range(5):
            self.pub.publish(message(i, 'GO'))
        pattern = os.path.join(self.data_dir, self.project + '_*.bag*')
        found = wait_for(lambda: glob.glob(pattern), bool, what='a bag matching %s' % pattern)
        self.assertRegex(os.path.basename(found[0]), r'^%s_\d{4}-\d\d-\d\d-\d\d-\d\d-\d\d\.bag(\.active)?$'
                         % self.project)

    def run_bad_param(self):
        """A bad parameter ends the node with exit code 2 and a message naming it."""
        # flush_period_s 1e9: a SIGKILL would lose every row, where the README promises a second.
        for param, value in (('flush_period_s', 'often'), ('flush_period_s', '1e9'), ('required_parts', 'tail'),
                             ('project', 'a/b')):
            # The script itself, not rosrun: rosrun's search trips over the workspace symlink.
            script = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts', 'listener.py')
            proc = subprocess.run([sys.executable, script, '__name:=bad_listener',
                                   '_%s:=%s' % (param, value), '_data_dir:=' + self.data_dir],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=60,
                                  universal_newlines=True)
            self.assertEqual(proc.returncode, 2, proc.stdout)
            self.assertIn('parameter %s' % param, proc.stdout)


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'logger_test', LoggerTest, sys.argv)
