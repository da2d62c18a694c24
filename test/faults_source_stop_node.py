#!/usr/bin/env python3
"""rostest node: the camera topic stops delivering frames mid-run.

Chain (each its own process, started here): images on ``camera/image_raw`` -> the real
holistic publisher (pose, ``frame_timeout_s`` 0.5) -> detector -> robot control (gesture
timeout 2 s, longer than the frame timeout, so that only the "nobody" path can stop the
robot in time). A real photo of a person drives the robot; then the images stop: the
publisher must say so, publish an all-absent "nobody" message, the detector an empty
gesture, and robot control a zero Twist, giving "nobody in view" as its first reason.
"""

import os
import shutil
import sys
import tempfile
import time
import unittest

import cv2
import rospy
import rostest
from cv_bridge import CvBridge
from sensor_msgs.msg import Image

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from cmd_vel_probe import STOP_BOUND_S, TwistProbe, is_zero  # noqa: E402
from faults_replay_node import Node, RosoutWatcher, detector_args, train_bundle, wait_until  # noqa: E402
from media import REGISTRY_MEDIA  # noqa: E402
from ros_helpers import DEADLINE_S  # noqa: E402

from sk_tracking.msg import Gesture, Holistic  # noqa: E402

FRAME_TIMEOUT_S = 0.5
ROBOT_TIMEOUT_S = 2.0  # robot control's upper limit; 1.5 s after the publisher's "nobody"
MARGIN_S = STOP_BOUND_S  # generous, for a busy machine: the stop's cause is checked by its reason
# Whatever class the pose gets, the robot drives: the test is about frames stopping.
ACTIONS = 'mapping:\n  GO: {action: GO, min_probability: 0.0}\n  STOP: {action: GO, min_probability: 0.0}\n'


class SourceStopTest(unittest.TestCase):

    def setUp(self):
        photo = os.path.join(REGISTRY_MEDIA, 'astronaut.png')
        if not os.path.exists(photo):
            self.skipTest('%s is absent (make setup fetches it): no person to drive with' % photo)
        self.image = cv2.imread(photo)
        self.dir = tempfile.mkdtemp(prefix='sk_faults_source_')
        train_bundle(self.dir)
        actions = os.path.join(self.dir, 'any.yaml')
        with open(actions, 'w') as f:
            f.write(ACTIONS)
        self.nodes = [
            Node('holistic_publisher.py', 'mediapipe', ['_source:=topic:camera/image_raw', '_solution:=pose',
                                                        '_frame_timeout_s:=%g' % FRAME_TIMEOUT_S], self.dir),
            Node('detector.py', 'detector', detector_args(self.dir, actions), self.dir),
            Node('robot_control.py', 'robot_control', ['_timeout_s:=%g' % ROBOT_TIMEOUT_S,
                                                       '_max_linear_accel_mps2:=5.0'], self.dir),
        ]
        self.watcher = RosoutWatcher()
        self.cmd = TwistProbe(('cmd_vel',))
        self.holistic = []
        self.gestures = []
        rospy.Subscriber('H_Topic', Holistic, lambda m: self.holistic.append((time.monotonic(), m)))
        rospy.Subscriber('gesture', Gesture, lambda m: self.gestures.append((time.monotonic(), m)))
        self.image_pub = rospy.Publisher('camera/image_raw', Image, queue_size=1)
        for node in self.nodes:
            node.start()

    def tearDown(self):
        for node in getattr(self, 'nodes', []):
            node.stop()
        shutil.rmtree(getattr(self, 'dir', '/nonexistent'), ignore_errors=True)

    def stop_reasons(self):
        """robot control's "stopped (...)" reasons so far, in order."""
        lines = [record[2] for record in self.watcher.matching('robot_control', 'stopped (')]
        return [text[text.index('stopped ('):] for text in lines]

    def test_frames_stop_publisher_says_nobody_and_the_robot_stops(self):
        bridge = CvBridge()
        frame = bridge.cv2_to_imgmsg(self.image, 'bgr8')
        t_end = time.monotonic() + 60.0
        while time.monotonic() < t_end:  # images until the robot drives
            frame.header.stamp = rospy.Time.now()
            self.image_pub.publish(frame)
            if self.cmd.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', 0.1):
                break
            time.sleep(0.1)
        self.assertTrue(self.cmd.wait_for(lambda t: t.linear.x > 0, 'cmd_vel', 0.1),
                        'the robot never drove on the photo:\n%s' % '\n'.join(n.output()[-1000:] for n in self.nodes))
        for _ in range(10):  # a second of steady driving
            frame.header.stamp = rospy.Time.now()
            self.image_pub.publish(frame)
            time.sleep(0.1)
        # robot control's log lines reach us (rospy latches /rosout: its last line comes in
        # as soon as we are connected).
        self.assertTrue(wait_until(lambda: self.watcher.matching('robot_control', ''), DEADLINE_S),
                        'no log line of robot control on /rosout')
        n_reasons = len(self.stop_reasons())
        t_stop = time.monotonic()
        nobody = wait_until(lambda: [t for t, m in self.holistic if t > t_stop and not any(m.present)], DEADLINE_S)
        self.assertTrue(nobody, 'the publisher sent no "nobody" message after the frames stopped')
        self.assertLess(nobody[0] - t_stop, FRAME_TIMEOUT_S + MARGIN_S)
        self.assertTrue(wait_until(lambda: self.watcher.matching('mediapipe', 'no frames from'), DEADLINE_S),
                        'the publisher did not say that frames stopped')
        empty = wait_until(lambda: [t for t, g in self.gestures if t > t_stop and g.name == ''], DEADLINE_S)
        self.assertTrue(empty, 'the detector did not pass "nobody" on')
        zero = self.cmd.wait_for(is_zero, 'cmd_vel', DEADLINE_S, t_stop)
        self.assertIsNotNone(zero, 'the robot did not stop')
        latency = zero[0] - t_stop
        print('frames stopped: nobody after %.3f s, zero Twist after %.3f s' % (nobody[0] - t_stop, latency))
        # Stopped by "nobody", not by the gesture timeout: the first reason robot control
        # gives after driving (was: a wall-clock bound, which a busy machine broke).
        reasons = wait_until(lambda: self.stop_reasons()[n_reasons:], DEADLINE_S)
        self.assertEqual(reasons[0] if reasons else None, 'stopped (nobody in view)', reasons)
        self.assertTrue(all(n.alive() for n in self.nodes))


if __name__ == '__main__':
    rospy.init_node('faults_source_stop')
    rostest.rosrun('sk_tracking', 'faults_source_stop', SourceStopTest)
