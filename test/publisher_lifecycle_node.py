#!/usr/bin/env python3
"""Starts the holistic publisher with bad and finite sources and checks how it ends."""

import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest

from sk_tracking.msg import Holistic

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                      'scripts', 'holistic_publisher.py')


def run_publisher(name, *params, timeout_s=60):
    """Runs the node to its end; returns (exit code, seconds, output)."""
    t0 = time.monotonic()
    proc = subprocess.run([sys.executable, SCRIPT, '__name:=' + name] + list(params),
                          capture_output=True, text=True, timeout=timeout_s)
    return proc.returncode, time.monotonic() - t0, proc.stdout + proc.stderr


class PublisherLifecycleTest(unittest.TestCase):
    def test_source_that_does_not_open_exits_1_naming_it(self):
        code, seconds, output = run_publisher('bad_source', '_source:=/no/such/clip.mp4')
        self.assertEqual(code, 1, output)
        self.assertIn('/no/such/clip.mp4', output)
        self.assertLess(seconds, 30)

    def test_absent_camera_exits_1_naming_it(self):
        code, seconds, output = run_publisher('bad_camera', '_source:=7')
        self.assertEqual(code, 1, output)
        self.assertIn('camera 7', output)
        self.assertLess(seconds, 30)

    def test_bad_parameter_exits_2_naming_it(self):
        code, _, output = run_publisher('bad_param', '_source:=/tmp/x.mp4', '_enable_pose:=perhaps')
        self.assertEqual(code, 2, output)
        self.assertIn('enable_pose', output)
        code, _, output = run_publisher('bad_solution', '_source:=/tmp/x.mp4', '_solution:=iris')
        self.assertEqual(code, 2, output)
        self.assertIn('solution', output)

    def test_video_that_ends_sends_nobody_and_exits_0(self):
        folder = tempfile.mkdtemp(prefix='sk_pub_')
        path = os.path.join(folder, 'short.avi')
        writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*'MJPG'), 10.0, (160, 120))
        for _ in range(8):
            writer.write(np.full((120, 160, 3), 128, np.uint8))
        writer.release()
        received = []
        lock = threading.Lock()

        def on_msg(msg):
            with lock:
                received.append(msg)
        sub = rospy.Subscriber('short/H_Topic', Holistic, on_msg, queue_size=100)
        # Give the subscription time to connect before the publisher starts sending.
        code, _, output = run_publisher('short', '_source:=' + path, '_realtime:=true',
                                        '_topic:=short/H_Topic', '_enable_face_mesh:=disable')
        time.sleep(0.5)
        sub.unregister()
        self.assertEqual(code, 0, output)
        self.assertIn('ended after 8 frames', output)
        with lock:
            self.assertGreaterEqual(len(received), 2, 'publisher messages not received')
            last = received[-1]
        self.assertFalse(any(last.present), 'the last message must say nobody')
        self.assertFalse(any(last.H_Key))
        self.assertEqual((last.width, last.height), (160, 120))


if __name__ == '__main__':
    rospy.init_node('publisher_lifecycle')
    rostest.rosrun('sk_tracking', 'publisher_lifecycle', PublisherLifecycleTest)
