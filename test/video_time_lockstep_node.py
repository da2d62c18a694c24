#!/usr/bin/env python3
"""rostest: in video time a slow, uneven gesture source changes nothing.

The launch plays a short performance of the registry video's real frames through the
video-time publisher -> a gesture node that sleeps a random 0-150 ms per frame ->
robot control -> the simulator following /clock. This node records every frame and the
odometry, then computes in-process, with no ROS and no waiting, what an infinitely fast
machine would do with the same frames (same MediaPipe, same rule, same RobotControl,
same physics), and checks: every frame reached the gesture node, and the simulated base
was at the same place at every frame's time, to a millimetre.
"""

import math
import os
import threading
import unittest

import rospy
import rostest
from lockstep_gesture_node import rule
from nav_msgs.msg import Odometry
from ros_helpers import wait_for

from sk_tracking.control.robot_control import ZERO, RobotControl
from sk_tracking.demo.report import yaw_from_quaternion
from sk_tracking.msg import Gesture, Holistic
from sk_tracking.perception.landmark_detector import LandmarkDetector
from sk_tracking.perception.layout import Layout
from sk_tracking.perception.performance import PerformanceSource
from sk_tracking.perception.video_time import DEFAULT_CLOCK_START_S, VideoClock
from sk_tracking.sim import DiffDriveBase, SimWorld

HERE = os.path.dirname(os.path.abspath(__file__))
PERFORMANCE = os.path.join(HERE, 'video_time_performance.yaml')
ROBOT = dict(linear_speed_mps=0.5, angular_speed_radps=1.5, max_linear_mps=1.0, max_angular_radps=2.0,
             max_linear_accel_mps2=2.0, max_angular_accel_radps2=6.0, timeout_s=0.5, rate_hz=20.0,
             stop_repeats=3)  # config/robots/demo_husky.yaml, which the launch loads


def replay_without_ros():
    """{frame stamp: (x, y, yaw)} of an ideal run: each frame fully handled before the next."""
    source = PerformanceSource(PERFORMANCE)
    clock = VideoClock(source.fps, DEFAULT_CLOCK_START_S)
    detector = LandmarkDetector('pose', ('pose',))
    width, height = source.frame_size
    import numpy as np
    detector.process(np.zeros((height, width, 3), np.uint8))  # the publisher's warm-up
    layout = detector.layout
    now = [0.0]
    control = RobotControl(lambda v: None, clock=lambda: now[0], **ROBOT)
    poses = {}
    with SimWorld() as world:
        base = DiffDriveBase(world, cmd_timeout_s=0.5, max_linear_mps=1.0, max_angular_radps=2.0)
        origin_s = clock.stamp_s(-1)

        def handle(stamp_s, name, action):
            now[0] = stamp_s
            control.apply_gesture(name, action, now=stamp_s)
            velocity = control.publish_once_in_cmd_vel(stamp_s) or ZERO
            base.set_twist(velocity.linear_mps, velocity.angular_radps)

        handle(origin_s, '', '')  # the start-up probe: nobody
        frames = list(source)
        for frame in frames + [None]:
            index = frame.index if frame is not None else len(frames)
            stamp_s = clock.stamp_s(index)
            world.run_until(stamp_s - origin_s)
            odom = base.odometry()
            poses[round(stamp_s, 6)] = (odom.x_m, odom.y_m, odom.yaw_rad)
            if frame is None:
                break
            detection = detector.process(frame.image)
            # Through the message's packing, as the gesture node sees it.
            h_key, present = layout.pack(detection.landmarks)
            landmarks = Layout(layout.parts).unpack(h_key, present)
            handle(stamp_s, *rule(landmarks))
    detector.close()
    return poses, len(frames)


class VideoTimeLockstep(unittest.TestCase):
    def test_a_slow_gesture_source_drives_the_same_path_as_an_infinitely_fast_one(self):
        lock = threading.Lock()
        frames, gestures, poses = [], [], {}

        def on_frame(msg):
            with lock:
                frames.append(msg.header.stamp.to_sec())

        def on_gesture(msg):
            with lock:
                gestures.append(msg.header.stamp.to_sec())

        def on_odom(msg):
            q = msg.pose.pose.orientation
            with lock:
                poses[round(msg.header.stamp.to_sec(), 6)] = (
                    msg.pose.pose.position.x, msg.pose.pose.position.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))
        rospy.Subscriber('H_Topic', Holistic, on_frame, queue_size=500)
        rospy.Subscriber('gesture', Gesture, on_gesture, queue_size=500)
        rospy.Subscriber('odom', Odometry, on_odom, queue_size=500)

        n_frames = PerformanceSource(PERFORMANCE).performance.n_frames
        end_s = round(VideoClock(30.0).stamp_s(n_frames), 6)

        def state():
            with lock:
                return max(frames, default=0.0), max(poses, default=0.0)
        wait_for(state, lambda s: s[0] >= end_s - 1e-6 and s[1] >= end_s - 1e-6, timeout_s=300.0,
                 what='the replay to reach its last frame (t=%.3f s) in landmarks and odometry' % end_s)
        expected, n = replay_without_ros()
        self.assertEqual(n, n_frames)
        with lock:
            replayed = [t for t in frames if t >= DEFAULT_CLOCK_START_S - 1e-6]
            acted = [t for t in gestures if t >= DEFAULT_CLOCK_START_S - 1e-6]
            got = dict(poses)
        self.assertEqual(len(replayed), n_frames + 1, 'every frame and the final "nobody" published once')
        self.assertEqual(sorted(set(acted)), sorted(set(replayed)), 'the slow gesture node saw every frame')
        moved = math.hypot(*expected[end_s][:2])
        self.assertGreater(moved, 0.3, 'the performance should drive the base somewhere')
        worst = 0.0
        for t, (x, y, yaw) in sorted(expected.items()):
            self.assertIn(t, got, 'no odometry stamped %.3f s' % t)
            gx, gy, gyaw = got[t]
            worst = max(worst, math.hypot(gx - x, gy - y))
            self.assertLess(math.hypot(gx - x, gy - y), 1e-3, 'at t=%.3f s the base was at %s, ideally %s'
                            % (t, (gx, gy), (x, y)))
            self.assertLess(abs(math.degrees(gyaw - yaw)), 0.1, 'heading at t=%.3f s' % t)
        rospy.loginfo('video-time lockstep: %d frames, base moved %.2f m, worst deviation %.2g m',
                      n_frames, moved, worst)


if __name__ == '__main__':
    rospy.init_node('video_time_lockstep_test')
    rostest.rosrun('sk_tracking', 'video_time_lockstep', VideoTimeLockstep)
