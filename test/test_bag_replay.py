"""A bag of a video-time run, replayed with ``source: bag:FILE`` in video time, drives the
same path as the run it recorded (issue #24 item 3, #25 item 2).

Run 1 plays a performance of the registry video's real frames through the video-time
chain of the video_time rostests (publisher -> gesture rule -> robot control -> the
simulator following /clock; test/bag_replay_chain.launch) while the package's recorder
(``bag_recorder.py --video-time``, inside the lockstep, started late on purpose) keeps
``H_Topic`` and ``odom``: the bag holds the whole run, start-up probes and every frame. Run 2 replays that bag's
Holistic messages (``bag:FILE``, its one Holistic topic) through the same chain, and run 3
a bag of the performance's frames as PNG CompressedImages (``bag:FILE:/camera/image``)
through MediaPipe. Each run's base path (odometry at every frame's time, every frame)
must match run 1's within 1 cm and 1 degree. Bad ``bag:`` values end the publisher with
one line: exit 1 for a missing file, 2 for a topic the bag does not have.
"""

import math
import os
import signal
import socket
import subprocess
import time

import media
import pytest

from sk_tracking.demo.report import yaw_from_quaternion
from sk_tracking.perception.performance import PerformanceSource
from sk_tracking.perception.video_time import DEFAULT_CLOCK_START_S, VideoClock

rosbag = pytest.importorskip('rosbag')
rosgraph = pytest.importorskip('rosgraph')

pytestmark = pytest.mark.system  # starts programs (roscore, roslaunch): make test only, not make test-fast

HERE = os.path.dirname(os.path.abspath(__file__))
PERFORMANCE = os.path.join(HERE, 'video_time_performance.yaml')
CHAIN = os.path.join(HERE, 'bag_replay_chain.launch')
RUN_DEADLINE_S = 400
DEADLINE_S = 60
#: The issue's bound, at every frame. A bag that holds the whole run (the recorder in the
#: lockstep makes sure of it) replays exactly (0.0 mm); one that missed the run's first
#: frame (rosbag record connecting late) replayed 14.5 mm and 0.43 deg off.
TOLERANCE_M = 0.01
TOLERANCE_DEG = 1.0
#: Every run's recorder starts this long after the chain (wall seconds), later than a
#: recorder beside the chain could afford: the lockstep holds the run until it is there.
RECORDER_DELAY_S = 3


@pytest.fixture(scope='module')
def master(tmp_path_factory):
    """A roscore of our own on a free port, logs in a temporary ROS_HOME."""
    media.registry('sports2d_demo.mp4')
    with socket.socket() as s:
        s.bind(('localhost', 0))
        port = s.getsockname()[1]
    home = tmp_path_factory.mktemp('ros_home')
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOME=str(home))
    core = subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    master = rosgraph.Master('/bag_replay_test', master_uri=env['ROS_MASTER_URI'])
    deadline = time.monotonic() + DEADLINE_S
    while True:
        try:
            master.getPid()
            break
        except Exception:  # not up yet (ConnectionRefusedError, socket errors)
            assert time.monotonic() < deadline, 'roscore did not come up within %d s' % DEADLINE_S
            time.sleep(0.2)
    yield env, master
    os.killpg(core.pid, signal.SIGINT)
    core.wait(30)


def run_chain(env, source, bag_dir, clock_start_s=DEFAULT_CLOCK_START_S):
    """One run of the chain on ``source``, H_Topic and odom recorded in the lockstep; (bag, log)."""
    return recorded_launch(env, [CHAIN, 'source:=' + source, 'clock_start_s:=%g' % clock_start_s,
                                 'record_dir:=%s' % bag_dir, 'recorder_delay_s:=%g' % RECORDER_DELAY_S], bag_dir)


def recorded_launch(env, launch_args, bag_dir, timeout_s=RUN_DEADLINE_S):
    """``roslaunch launch_args``, which must end by itself with its recorder's one bag closed
    in ``bag_dir``; returns (the bag's path, the launch's output)."""
    os.makedirs(str(bag_dir), exist_ok=True)
    out = subprocess.run(['roslaunch'] + list(launch_args), env=env, capture_output=True, text=True,
                         timeout=timeout_s, stdin=subprocess.DEVNULL)
    log = out.stdout + out.stderr
    names = sorted(os.listdir(str(bag_dir)))
    bags = [n for n in names if n.endswith('.bag')]
    assert len(bags) == 1 and not any(n.endswith('.active') for n in names), (
        'the recorder should leave one closed bag in %s, found %s\n%s' % (bag_dir, names, log[-3000:]))
    return os.path.join(str(bag_dir), bags[0]), log


def read_topic(path, topic):
    with rosbag.Bag(str(path)) as bag:
        return [msg for _, msg, _ in bag.read_messages(topics=[topic])]


def poses(path):
    """{stamp (s, 6 decimals): (x, y, yaw)} of a bag's odometry."""
    out = {}
    for msg in read_topic(path, '/odom'):
        q = msg.pose.pose.orientation
        out[round(msg.header.stamp.to_sec(), 6)] = (msg.pose.pose.position.x, msg.pose.pose.position.y,
                                                    yaw_from_quaternion(q.x, q.y, q.z, q.w))
    return out


def frame_stamps():
    """The stamps of the performance's frames in video time, and the closing "nobody"'s."""
    source = PerformanceSource(PERFORMANCE)
    clock = VideoClock(source.fps, DEFAULT_CLOCK_START_S)
    return [round(clock.stamp_s(k), 6) for k in range(source.performance.n_frames + 1)]


def every_stamp(stamps, *recorded):
    """``stamps`` (a run's frame times), checked to be in each of ``recorded`` (collections of stamps).

    With the recorder in the lockstep no frame is missing; ``rosbag record`` beside the
    chain once lost a run's first 25 of 103 frames (load 15), which fails here.
    """
    for held in recorded:
        missing = [t for t in stamps if t not in held]
        assert not missing, 'a bag lacks %d of %d frame times: %s' % (len(missing), len(stamps), missing[:5])
    return stamps


def compare_paths(recorded, replayed, stamps):
    """The worst (position m, heading deg) difference of two runs at every frame time (both bags hold each)."""
    worst_m = worst_deg = 0.0
    for t in every_stamp(stamps, recorded, replayed):
        (x, y, yaw), (rx, ry, ryaw) = recorded[t], replayed[t]
        worst_m = max(worst_m, math.hypot(rx - x, ry - y))
        worst_deg = max(worst_deg, abs(math.degrees(math.atan2(math.sin(ryaw - yaw), math.cos(ryaw - yaw)))))
    return worst_m, worst_deg


def landmark_stamps(path):
    return [round(m.header.stamp.to_sec(), 6) for m in read_topic(path, '/H_Topic')]


@pytest.fixture(scope='module')
def recorded_run(master, tmp_path_factory):
    """Run 1: the performance through the chain, H_Topic and odom recorded; (bag, log)."""
    env, _ = master
    return run_chain(env, 'performance:' + PERFORMANCE, tmp_path_factory.mktemp('run1'))


def test_the_recorded_run_drove_somewhere_and_its_bag_holds_every_frame(recorded_run):
    bag, log = recorded_run
    stamps = frame_stamps()
    held = landmark_stamps(bag)
    every_stamp(stamps, set(held), set(poses(bag)))
    # ... and the start-up probes before frame 0: the recorder answered them before the run began.
    assert held[0] < stamps[0], 'the bag starts at %.3f s, not with the probes before %.3f s' % (held[0], stamps[0])
    end = poses(bag)[stamps[-1]]
    assert math.hypot(end[0], end[1]) > 0.3, 'the performance should drive the base somewhere: %s' % (end,)


def test_a_bag_of_holistic_messages_replays_the_same_path(recorded_run, master, tmp_path):
    env, _ = master
    bag, _ = recorded_run
    # A bag keeps its recorded times: another clock_start_s changes nothing.
    replay, log = run_chain(env, 'bag:%s' % bag, tmp_path / 'replay', clock_start_s=7.0)
    stamps = frame_stamps()
    worst_m, worst_deg = compare_paths(poses(bag), poses(replay), stamps)
    assert worst_m < TOLERANCE_M and worst_deg < TOLERANCE_DEG, (worst_m, worst_deg, log[-2000:])
    # The very messages, one for one, at the very times (the start-up probes before frame 0 aside).
    def messages(path):
        found = {}
        for m in read_topic(path, '/H_Topic'):
            t = round(m.header.stamp.to_sec(), 6)
            if t >= stamps[0] - 1e-6:
                assert t not in found, 'two messages stamped %.3f s in %s' % (t, path)
                found[t] = (list(m.H_Key), list(m.present))
        return found
    first, again = messages(bag), messages(replay)
    assert set(again) == set(first) == set(stamps), (
        'the runs sent other messages: %s' % sorted(set(again) ^ set(first) ^ set(stamps))[:5])
    assert all(again[t] == first[t] for t in stamps), 'a replayed message differs from the recorded one'
    print('holistic bag replay: %d frames, worst %.2g m, %.2g deg' % (len(stamps), worst_m, worst_deg))


def write_image_bag(path, topic='/camera/image'):
    """The performance's frames as PNG CompressedImages (lossless) stamped in video time."""
    import cv2
    import rospy
    from sensor_msgs.msg import CompressedImage
    source = PerformanceSource(PERFORMANCE)
    clock = VideoClock(source.fps, DEFAULT_CLOCK_START_S)
    with rosbag.Bag(str(path), 'w') as bag:
        for frame in source:
            ok, data = cv2.imencode('.png', frame.image)
            assert ok
            msg = CompressedImage(format='png', data=data.tobytes())
            msg.header.stamp = rospy.Time.from_sec(clock.stamp_s(frame.index))
            msg.header.frame_id = 'camera'
            bag.write(topic, msg, msg.header.stamp)


def test_a_bag_of_images_replays_the_same_path_through_mediapipe(recorded_run, master, tmp_path):
    env, _ = master
    bag, _ = recorded_run
    images = tmp_path / 'images.bag'
    write_image_bag(images)
    replay, log = run_chain(env, 'bag:%s:/camera/image' % images, tmp_path / 'replay', clock_start_s=7.0)
    worst_m, worst_deg = compare_paths(poses(bag), poses(replay), frame_stamps())
    assert worst_m < TOLERANCE_M and worst_deg < TOLERANCE_DEG, (worst_m, worst_deg, log[-2000:])
    print('image bag replay: worst %.2g m, %.2g deg' % (worst_m, worst_deg))


def publisher(env, source):
    return subprocess.run(['rosrun', 'sk_tracking', 'holistic_publisher.py', '_source:=' + source,
                           '_solution:=pose', '_video_time:=true'],
                          env=env, capture_output=True, text=True, timeout=DEADLINE_S * 3, stdin=subprocess.DEVNULL)


def fatal_lines(out):
    return [line for line in (out.stdout + out.stderr).splitlines() if '[FATAL]' in line]


def test_a_missing_bag_ends_the_publisher_with_one_line_and_exit_1(master, tmp_path):
    env, _ = master
    out = publisher(env, 'bag:%s' % (tmp_path / 'nope.bag'))
    lines = fatal_lines(out)
    assert out.returncode == 1 and len(lines) == 1 and 'nope.bag: no such bag' in lines[0], out.stdout + out.stderr


def test_a_topic_the_bag_lacks_is_a_bad_source_parameter(recorded_run, master):
    env, _ = master
    bag, _ = recorded_run
    out = publisher(env, 'bag:%s:/camera/image' % bag)
    lines = fatal_lines(out)
    assert out.returncode == 2 and len(lines) == 1, out.stdout + out.stderr
    assert 'parameter source' in lines[0] and '/H_Topic' in lines[0], lines
