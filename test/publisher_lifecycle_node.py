#!/usr/bin/env python3
"""Starts the holistic publisher with bad and finite sources and checks how it ends.

Also: the warm-up keeps a real-time video from losing its first frames while MediaPipe
loads, and video time delivers every frame stamped with the video's time, /clock first.
"""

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
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Header

from sk_tracking.msg import Holistic

SCRIPT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                      'scripts', 'holistic_publisher.py')


def run_publisher(name, *params, timeout_s=60):
    """Runs the node to its end; returns (exit code, seconds, output)."""
    t0 = time.monotonic()
    proc = subprocess.run([sys.executable, SCRIPT, '__name:=' + name] + list(params),
                          capture_output=True, text=True, timeout=timeout_s)
    return proc.returncode, time.monotonic() - t0, proc.stdout + proc.stderr


def write_short_video(n_frames=8, fps=10.0):
    folder = tempfile.mkdtemp(prefix='sk_pub_')
    path = os.path.join(folder, 'short.avi')
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*'MJPG'), fps, (160, 120))
    for _ in range(n_frames):
        writer.write(np.full((120, 160, 3), 128, np.uint8))
    writer.release()
    return path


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

    def test_a_rate_of_1e_300_hz_or_an_unnamed_topic_exits_2_without_a_traceback(self):
        # issue #26: the first slept 1e300 s (OverflowError), the second subscribed to ''
        # ('topic:' reads as YAML {topic: null}, which rospy.init_node could not set; quoted,
        # it is the string, which publisher_config refuses)
        for name, params, says in (('tiny_rate', ['_source:=/tmp/x.mp4', '_rate_hz:=1e-300'], 'parameter rate_hz'),
                                   ('no_topic', ['_source:=topic:'], 'parameter source'),
                                   ('no_topic_quoted', ["_source:='topic:'"], 'parameter source')):
            code, _, output = run_publisher(name, *params)
            self.assertEqual(code, 2, output)
            self.assertIn(says, output)
            self.assertNotIn('Traceback', output)

    def test_video_time_refuses_a_camera_and_sync_topics_need_video_time(self):
        code, _, output = run_publisher('vt_camera', '_source:=camera:7', '_video_time:=true')
        self.assertEqual(code, 2, output)
        self.assertIn('parameter video_time', output)
        code, _, output = run_publisher('vt_sync', '_source:=/tmp/x.mp4', '_sync_topics:=/a')
        self.assertEqual(code, 2, output)
        self.assertIn('sync_topics', output)

    def test_video_time_delivers_every_frame_stamped_with_the_videos_time(self):
        path = write_short_video(n_frames=8, fps=10.0)
        received, clocks = [], []
        lock = threading.Lock()
        ack = rospy.Publisher('vt/ack', Header, queue_size=100)

        def on_msg(msg):
            with lock:
                received.append(msg)
            ack.publish(msg.header)  # the publisher waits for this before its next frame

        def on_clock(msg):
            with lock:
                clocks.append(msg.clock.to_sec())
        sub = rospy.Subscriber('vt/H_Topic', Holistic, on_msg, queue_size=100)
        clock_sub = rospy.Subscriber('/clock', Clock, on_clock, queue_size=100)
        # A slow consumer: every frame must still come, none dropped.
        code, _, output = run_publisher('vt', '_source:=' + path, '_video_time:=true', '_topic:=vt/H_Topic',
                                        '_sync_topics:=/vt/ack', '_enable_face_mesh:=disable')
        sub.unregister()
        clock_sub.unregister()
        self.assertEqual(code, 0, output)
        self.assertIn('ended after 8 frames', output)
        self.assertIn('acknowledgement timeouts: none', output)
        with lock:
            stamps = [m.header.stamp.to_sec() for m in received]
            seen_clocks = list(clocks)
        # Start-up probes (nobody, before 1.0 s), then frames 0..7 at 1.0 + k / 10, then nobody.
        frames = [round(t, 6) for t in stamps if t >= 1.0 - 1e-9]
        self.assertEqual(frames, [round(1.0 + k / 10.0, 6) for k in range(9)])
        self.assertTrue(all(t < 1.0 for t in stamps[:len(stamps) - 9]))
        self.assertFalse(any(received[-1].present))
        self.assertEqual(seen_clocks, sorted(seen_clocks), 'ROS time must never go back')
        self.assertAlmostEqual(seen_clocks[-1], 1.8, places=6)

    def test_video_that_ends_sends_nobody_and_exits_0(self):
        # 10 frames/s, real time: MediaPipe's model loading (the first inference) takes
        # longer than several frames; the warm-up before the video's clock starts keeps it
        # from eating the first frames (without it: "ended after 4 frames").
        path = write_short_video(n_frames=8, fps=10.0)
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
