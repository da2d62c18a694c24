#!/usr/bin/env python3
"""rostest: a demo run's H_Topic bag played three times with ``rosbag play --clock`` into
replay.launch (detector, robot control, the simulator following /clock) in one master.

The bag holds the landmarks the demo's publisher sends for the performance
(config/demo_performance.yaml: MediaPipe on the registry video's real frames, stamped in
video time, and the closing "nobody"), each written at its stamp, as ``rosbag record``
of a video-time run writes them. The model is the demo's (recorded and trained from the
same video, as ``make demo`` does). Three plays: at the bag's rate, again, and at twice
four times its rate (frames 8 ms apart, several to a socket read). Checks, per play: the
detector classified (nearly) every frame of the bag (issue #24: 302 of 362 with its old
queue of one), one simulator reset on each play after the first and the base back at its
start pose; on the two plays at the bag's rate the base drove the performance's path
(forward, a left turn, forward).

Private parameters: ``queue_size``, passed to replay.launch (``none``: the nodes' replay
default; ``1``, the old queue, gives the "before" figures it logs, and fails when frames
were dropped, as it should), ``play_deadline_s`` (each play's wait for the bag's last
frame to be classified and the base to reach its time, wall s) and ``burst_rate`` (the
third play's rate factor).
"""

import math
import os
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rosbag
import rospy
import rostest
from nav_msgs.msg import Odometry

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
import media  # noqa: E402
from ros_helpers import RosoutLog, wait_for  # noqa: E402
from rviz_view import start_launch, stop, tail, train_demo_model  # noqa: E402

from sk_tracking.demo.report import yaw_from_quaternion  # noqa: E402
from sk_tracking.msg import Gesture  # noqa: E402
from sk_tracking.perception.landmark_detector import LandmarkDetector  # noqa: E402
from sk_tracking.perception.performance import PerformanceSource  # noqa: E402
from sk_tracking.perception.video_time import DEFAULT_CLOCK_START_S, VideoClock  # noqa: E402
from sk_tracking.ros.convert import to_holistic  # noqa: E402

ROOT = os.path.dirname(HERE)
PERFORMANCE = os.path.join(ROOT, 'config', 'demo_performance.yaml')
#: Generous, for a busy 2-core machine: a play lasts the bag's 12 s of wall time.
PLAY_DEADLINE_S = 180.0
NODES_DEADLINE_S = 120.0
#: The simulator's line on a jump back (scripts/simulator.py).
RESET_TEXT = 'reset to the start'
#: The third play's rate factor: frames 8 ms apart, which arrive several to a read (and,
#: on a busy machine, faster than the detector's 5-13 ms a frame): a queue of one keeps
#: the newest of each read, a replay's queue takes them all.
BURST_RATE = 4.0
#: "Nearly every frame": a play may lose this share of the bag's frames on a machine far
#: busier than the detector's 13 ms a frame allows (none lost here in every run; the old
#: queue of one lost 14-55 % at 2x-4x).
MAX_LOST_SHARE = 0.01
#: The simulator's last odometry of a play is stamped with rosbag play's last /clock,
#: the bag's last message time, within a few clock periods (100 Hz).
CLOCK_SLACK_S = 0.1


def build_bag(path):
    """Writes the demo performance's H_Topic messages to ``path``; returns their stamps (s)."""
    source = PerformanceSource(PERFORMANCE)
    clock = VideoClock(source.fps, DEFAULT_CLOCK_START_S)
    detector = LandmarkDetector('pose', ('pose',))
    stamps = []
    try:
        with rosbag.Bag(path, 'w') as bag:
            n = 0
            for frame in source:
                stamp = rospy.Time.from_sec(clock.stamp_s(frame.index))
                bag.write('/H_Topic', to_holistic(detector.layout, detector.process(frame.image), stamp), t=stamp)
                stamps.append(round(stamp.to_sec(), 6))
                n += 1
            # The publisher's closing "nobody", one frame after the last.
            end = rospy.Time.from_sec(clock.stamp_s(n))
            nobody = to_holistic(detector.layout, None, end)
            nobody.width, nobody.height = source.frame_size
            bag.write('/H_Topic', nobody, t=end)
            stamps.append(round(end.to_sec(), 6))
    finally:
        detector.close()
    return stamps


def subscribers_of(topic):
    import rosgraph
    _, subs, _ = rosgraph.Master('/replay_bag_test').getSystemState()
    return next((nodes for name, nodes in subs if name == topic), [])


def last_state(observe, until, deadline_s, period_s=0.1):
    """Polls ``observe()`` until ``until(state)`` or ``deadline_s`` of wall time; returns the
    last state either way (the test asserts on its figures, which a failure then shows)."""
    end = time.monotonic() + deadline_s
    state = observe()
    while not until(state) and time.monotonic() < end:
        time.sleep(period_s)
        state = observe()
    return state


def path_of(poses):
    """(distance driven m, heading change deg, distance of the first pose from the start m)."""
    if not poses:
        return 0.0, 0.0, None
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(poses, poses[1:]))
    turn = 0.0
    for a, b in zip(poses, poses[1:]):
        turn += math.atan2(math.sin(b[2] - a[2]), math.cos(b[2] - a[2]))
    return length, math.degrees(turn), math.hypot(poses[0][0], poses[0][1])


class ReplayBag(unittest.TestCase):

    def test_a_bag_played_twice_is_classified_whole_and_drives_the_base_both_times(self):
        video = media.registry('sports2d_demo.mp4')
        work = tempfile.mkdtemp(prefix='sk_tracking_replay_')
        data_dir = os.path.join(work, 'data')
        os.makedirs(data_dir)
        env = dict(os.environ, GLOG_minloglevel='2', TF_CPP_MIN_LOG_LEVEL='2', MPLBACKEND='Agg')
        model = train_demo_model(video, data_dir, env=env)
        bag_path = os.path.join(work, 'demo_run.bag')
        stamps = build_bag(bag_path)
        frames = set(stamps)
        rospy.loginfo('replay bag: %d H_Topic frames, %.3f to %.3f s', len(stamps), stamps[0], stamps[-1])

        lock = threading.Lock()
        gestures, odoms = [], []  # per arrival: stamp; (stamp, x, y, yaw)

        def on_gesture(msg):
            with lock:
                gestures.append(round(msg.header.stamp.to_sec(), 6))

        def on_odom(msg):
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            with lock:
                odoms.append((msg.header.stamp.to_sec(), p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w)))
        rospy.Subscriber('gesture', Gesture, on_gesture, queue_size=2000)
        rospy.Subscriber('odom', Odometry, on_odom, queue_size=2000)
        log = RosoutLog()

        queue_size = str(rospy.get_param('~queue_size', 'none'))
        deadline_s = float(rospy.get_param('~play_deadline_s', PLAY_DEADLINE_S))
        burst_rate = float(rospy.get_param('~burst_rate', BURST_RATE))
        launch_log = os.path.join(work, 'replay_launch.log')
        launch = start_launch(['roslaunch', '--screen', 'sk_tracking', 'replay.launch', 'model:=' + model,
                               'data_dir:=' + data_dir, 'queue_size:=' + queue_size], env, launch_log)
        try:
            wait_for(lambda: (subscribers_of('/H_Topic'), subscribers_of('/gesture'), subscribers_of('/clock')),
                     lambda s: '/detector' in s[0] and '/robot_control' in s[1] and '/simulator' in s[2],
                     NODES_DEADLINE_S, 'the detector on H_Topic, robot control on gesture, the simulator on /clock')
            log.wait_connected('/simulator', NODES_DEADLINE_S)
            results = []
            for play, rate in ((1, 1.0), (2, 1.0), (3, burst_rate)):
                with lock:
                    g0, o0 = len(gestures), len(odoms)
                resets_before = sum(RESET_TEXT in line for line in log.lines('/simulator'))
                out = subprocess.run(['rosbag', 'play', '--clock', '--wait-for-subscribers', '-q', '-r', str(rate), bag_path],
                                     env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                                     timeout=PLAY_DEADLINE_S)
                self.assertEqual(out.returncode, 0, out.stdout[-2000:] + out.stderr[-2000:])

                def state():
                    with lock:
                        seen = set(gestures[g0:]) & frames
                        poses = [o[1:] for o in odoms[o0:]]
                        last_odom_s = max((o[0] for o in odoms[o0:]), default=0.0)
                    return len(seen), path_of(poses), stamps[-1] in seen, last_odom_s
                # The detector takes its frames in order, so once the bag's last frame is
                # classified every frame it will classify is in; the base has driven the
                # whole path once the simulator stepped to that frame's time.
                classified, (length_m, turn_deg, first_m), _, _ = last_state(
                    state, lambda s: s[2] and s[3] >= stamps[-1] - CLOCK_SLACK_S, deadline_s)
                resets = sum(RESET_TEXT in line for line in log.lines('/simulator')) - resets_before
                results.append((classified, length_m, turn_deg, first_m, resets))
                rospy.loginfo('replay bag, play %d at %gx: %d of %d frames classified, drove %.2f m, turned %+.1f deg, '
                              'first pose %.3f m from the start, %d reset line(s)', play, rate, classified, len(frames),
                              length_m, turn_deg, first_m if first_m is not None else float('nan'), resets)
        except Exception:
            print(tail(launch_log), file=sys.stderr)
            raise
        finally:
            stop(launch)

        for play, (classified, length_m, turn_deg, first_m, resets) in enumerate(results, 1):
            self.assertGreaterEqual(classified, (1.0 - MAX_LOST_SHARE) * len(frames),
                                    'play %d: the detector classified %d of %d frames' % (play, classified, len(frames)))
            self.assertEqual(resets, 0 if play == 1 else 1, 'play %d: %d reset lines; a play after the first '
                             'resets the simulator once' % (play, resets))
            self.assertLess(first_m, 0.05, 'play %d: the base starts at its start pose' % play)
            if play <= 2:  # at the bag's own rate: the performance's path
                self.assertGreater(length_m, 1.0, 'play %d: the base should drive the performance' % play)
                self.assertGreater(turn_deg, 45.0, 'play %d: arms out turns the base left' % play)


if __name__ == '__main__':
    rospy.init_node('replay_bag_test')
    rostest.rosrun('sk_tracking', 'replay_bag', ReplayBag)
