#!/usr/bin/env python3
"""rostest node for launch/record.launch: schedule, clean end, rows, bag and its re-export."""

import csv
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest
import xmlrpc.client

import rosbag
import rosgraph
import rospy
import rostest


def node_pid(name):
    """The pid of a running node, or None once it has unregistered."""
    try:
        uri = rosgraph.Master('/record_test').lookupNode(name)
        return xmlrpc.client.ServerProxy(uri).getPid('/record_test')[2]
    except (rosgraph.MasterError, OSError):
        return None


def is_running(pid):
    """True while the process exists and is not a zombie (it unregisters before it ends)."""
    try:
        with open('/proc/%d/stat' % pid) as f:
            return f.read().rsplit(')', 1)[1].split()[0] != 'Z'
    except FileNotFoundError:
        return False


def wait_until(predicate, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if predicate():
            return True
        time.sleep(0.2)
    return predicate()


def read_rows(path):
    with open(path, newline='') as f:
        return list(csv.reader(f))[1:]


class RecordLaunchTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        rospy.init_node('record_test')
        cls.data_dir = rospy.get_param('~data_dir')
        cls.project = rospy.get_param('~project')
        cls.classes = rospy.get_param('~classes').split(',')
        cls.n = int(rospy.get_param('~samples_per_class'))

    @classmethod
    def tearDownClass(cls):
        for name in ('/listener', '/bag_recorder'):  # stop writers before their folder goes
            pid = node_pid(name)
            if pid is not None:
                os.kill(pid, signal.SIGINT)
                wait_until(lambda: not is_running(pid), 10.0)
        shutil.rmtree(cls.data_dir, ignore_errors=True)

    def test_record_launch(self):
        csv_path = os.path.join(self.data_dir, self.project + '.csv')
        json_path = os.path.join(self.data_dir, self.project + '.json')
        want = {c: self.n for c in self.classes}

        def counts():
            try:
                with open(json_path) as f:
                    return json.load(f)['classes']
            except (OSError, ValueError):
                return None
        self.assertTrue(wait_until(lambda: counts() == want, 90.0), 'metadata classes: %s' % counts())
        self.assertTrue(wait_until(lambda: node_pid('/mediapipe') is None, 20.0),
                        'the publisher did not end when the schedule was done')
        rows = read_rows(csv_path)
        self.assertEqual([r[0] for r in rows], [c for c in self.classes for _ in range(self.n)])

        pid = node_pid('/bag_recorder')
        self.assertIsNotNone(pid)
        os.kill(pid, signal.SIGINT)
        bags = []
        self.assertTrue(wait_until(lambda: bags.extend(glob.glob(os.path.join(self.data_dir, '*.bag'))) or bags,
                                   20.0), 'no closed bag in %s' % os.listdir(self.data_dir))
        with rosbag.Bag(bags[0]) as bag:
            names = [m.Name for _, m, _ in bag.read_messages()]  # its only topic: H_Topic
            topics = bag.get_type_and_topic_info().topics
        self.assertEqual([x for x in names if x], [r[0] for r in rows], '%s: %s' % (bags[0], topics))

        out = subprocess.run([sys.executable, '-m', 'sk_tracking', 'record', '--source', bags[0],
                              '--project', 'from_bag', '--data-dir', self.data_dir, '--json'],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=60)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertEqual(json.loads(out.stdout)['classes'], want)
        self.assertEqual(read_rows(os.path.join(self.data_dir, 'from_bag.csv')), rows)


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'record_launch', RecordLaunchTest, sys.argv)
