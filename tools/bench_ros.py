#!/usr/bin/env python3
"""The benchmark's measurements through real ROS: a roscore on its own port, real nodes.

Used by tools/bench.py; the ``feed`` and ``consume`` subcommands are the helper nodes it
starts as separate processes, so that their CPU and GIL are not the probe's:

    python tools/bench_ros.py feed --video V --fps 60 --duration-s 20 --log sent.json
    python tools/bench_ros.py consume

- throughput: scripts/holistic_publisher.py on a 640x480 video (as fast as it can,
  every frame processed) against raw ``Holistic/Hands/Pose.process()`` on the same
  frames, alternated in rounds in one run;
- latency: feeder (sensor_msgs/Image, capture stamp in the header) -> publisher ->
  H_Topic -> scripts/detector.py -> gesture -> scripts/robot_control.py -> cmd_vel, with
  0..N extra H_Topic consumers; frames alternate between a person and blank, so each
  change has a capture stamp and the first Twist that reflects it is timed;
- overload: frames at a rate above inference; latency over time.
"""

import argparse
import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from sk_tracking.bench.media import load_frames, write_video  # noqa: E402
from sk_tracking.bench.stats import rate_per_s, summarize, transition_latencies  # noqa: E402

IMAGE_TOPIC = 'bench/image'
SOLUTION_PARTS = {'holistic': 'right_hand,left_hand,pose', 'hands': 'right_hand,left_hand', 'pose': 'pose'}
PERSON, BLANK = 'person', 'blank'
NODE_STOP_TIMEOUT_S = 5.0


def free_port():
    with contextlib.closing(socket.socket(socket.AF_INET, socket.SOCK_STREAM)) as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def stop_process(proc, timeout_s=NODE_STOP_TIMEOUT_S):
    """SIGINT (as Ctrl-C) to a process this benchmark started and its group, then SIGKILL."""
    if proc.poll() is not None:
        return proc.returncode
    try:
        os.killpg(proc.pid, signal.SIGINT)
    except ProcessLookupError:
        return proc.poll()
    try:
        return proc.wait(timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        return proc.wait()


class Master:
    """A roscore on a free port, for this benchmark only; ``env`` points nodes at it.

    Args:
        log_dir: where ROS_HOME (and so every node's log) goes.
    """

    def __init__(self, log_dir):
        self.port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % self.port, ROS_HOME=log_dir,
                        GLOG_minloglevel='2', TF_CPP_MIN_LOG_LEVEL='2')
        self.log_dir = log_dir
        self.proc = None
        self.nodes = []

    def __enter__(self):
        import rosgraph
        os.makedirs(self.log_dir, exist_ok=True)
        log = open(os.path.join(self.log_dir, 'roscore.log'), 'w')
        self.proc = subprocess.Popen(['roscore', '-p', str(self.port)], env=self.env, stdout=log,
                                     stderr=subprocess.STDOUT, start_new_session=True)
        os.environ.update(ROS_MASTER_URI=self.env['ROS_MASTER_URI'], ROS_HOME=self.log_dir)
        deadline = time.monotonic() + 30
        master = rosgraph.Master('/bench', master_uri=self.env['ROS_MASTER_URI'])
        while time.monotonic() < deadline:
            try:
                master.getPid()
                return self
            except Exception:  # not up yet: ConnectionRefused and socket errors alike
                time.sleep(0.2)
        self.__exit__()
        raise RuntimeError('roscore on port %d did not come up' % self.port)

    def start(self, name, argv):
        """Starts a node process (argv after the interpreter) under this master, logging to a file."""
        log = open(os.path.join(self.log_dir, name + '.log'), 'w')
        proc = subprocess.Popen([sys.executable] + list(argv), env=self.env, stdout=log,
                                stderr=subprocess.STDOUT, start_new_session=True)
        self.nodes.append(proc)
        return proc

    def stop_nodes(self):
        for proc in reversed(self.nodes):
            stop_process(proc)
        self.nodes = []

    def __exit__(self, *exc):
        self.stop_nodes()
        if self.proc is not None:
            stop_process(self.proc, 10.0)


def script(name):
    return os.path.join(ROOT, 'scripts', name)


# --- helper nodes -----------------------------------------------------------------------

def feed_main(args):
    """Publishes frames on IMAGE_TOPIC at ``fps``, stamped at publication (the capture)."""
    import numpy as np
    import rospy
    from sensor_msgs.msg import Image
    rospy.init_node('bench_feeder')
    frames = load_frames(args.video, args.frames, start_frame=args.start_frame)
    blank = np.zeros_like(frames[0])
    pub = rospy.Publisher(IMAGE_TOPIC, Image, queue_size=1)
    deadline = time.monotonic() + 60
    while pub.get_num_connections() == 0 and time.monotonic() < deadline and not rospy.is_shutdown():
        time.sleep(0.05)
    time.sleep(0.5)
    height, width = frames[0].shape[:2]
    sent = []
    period_s = 1.0 / args.fps
    t0 = time.monotonic()
    i = 0
    shown = 0  # person frames shown since the last blank phase
    while not rospy.is_shutdown():
        now = time.monotonic()
        elapsed_s = now - t0
        if elapsed_s >= args.warmup_s + args.duration_s:
            break
        in_blank = args.phase_s > 0 and int(elapsed_s / args.phase_s) % 2 == 1
        # Each person phase starts again at the first frame: MediaPipe must find the person
        # from scratch there (tracking was lost on the blank frames), and the first frames
        # are chosen as ones where it does (see tools/bench.py DEFAULT_START_FRAME).
        shown = 0 if in_blank else shown + 1
        image = blank if in_blank else frames[(shown - 1) % len(frames)]
        msg = Image(height=height, width=width, encoding='bgr8', is_bigendian=0, step=width * 3,
                    data=image.tobytes())
        stamp_s = time.time()
        msg.header.stamp = rospy.Time.from_sec(stamp_s)
        pub.publish(msg)
        if elapsed_s >= args.warmup_s:
            sent.append((stamp_s, BLANK if in_blank else PERSON))
        i += 1
        next_s = t0 + i * period_s
        delay_s = next_s - time.monotonic()
        if delay_s > 0:
            time.sleep(delay_s)
    with open(args.log, 'w') as f:
        json.dump({'fps': args.fps, 'sent': sent}, f)
    time.sleep(0.5)


def consume_main(_args):
    """A simple H_Topic consumer: reads every message as the project's consumers do."""
    import rospy
    from sk_tracking.msg import Holistic
    from sk_tracking.ros.convert import HolisticReader
    rospy.init_node('bench_consumer', anonymous=True)
    reader = HolisticReader()
    rospy.Subscriber('H_Topic', Holistic, lambda msg: reader.read_or_warn(msg, 'H_Topic'), queue_size=1)
    rospy.spin()


# --- the probe (in the benchmark's own process) --------------------------------------------

class Probe:
    """Records arrival time, seq and stamp of H_Topic, gesture and cmd_vel messages."""

    def __init__(self):
        import rospy
        from geometry_msgs.msg import Twist
        from sk_tracking.msg import Gesture, Holistic
        self._lock = threading.Lock()
        self.clear()
        rospy.Subscriber('H_Topic', Holistic, self._on_holistic, queue_size=100)
        rospy.Subscriber('gesture', Gesture, self._on_gesture, queue_size=100)
        rospy.Subscriber('cmd_vel', Twist, self._on_twist, queue_size=100)

    def clear(self):
        with self._lock:
            self.holistic = []  # (arrival_s, seq, stamp_s, any part present)
            self.gestures = []  # (arrival_s, stamp_s, action)
            self.twists = []    # (arrival_s, linear_x)

    def _on_holistic(self, msg):
        now = time.time()
        with self._lock:
            self.holistic.append((now, msg.header.seq, msg.header.stamp.to_sec(), any(msg.present)))

    def _on_gesture(self, msg):
        now = time.time()
        with self._lock:
            self.gestures.append((now, msg.header.stamp.to_sec(), msg.action))

    def _on_twist(self, msg):
        now = time.time()
        with self._lock:
            self.twists.append((now, msg.linear.x))

    def snapshot(self):
        with self._lock:
            return list(self.holistic), list(self.gestures), list(self.twists)


def init_probe_node():
    import rospy
    rospy.init_node('bench_probe', disable_signals=True)
    return Probe()


# --- measurements -------------------------------------------------------------------------

def raw_pass(solution, rgb_frames, warmup):
    """Frames/s and per-frame ms of raw mp.solutions X.process() on RGB frames."""
    import mediapipe as mp
    from sk_tracking.perception.landmark_detector import BUNDLED_MODEL_COMPLEXITY
    if solution == 'holistic':
        model = mp.solutions.holistic.Holistic(model_complexity=BUNDLED_MODEL_COMPLEXITY)
    elif solution == 'hands':
        model = mp.solutions.hands.Hands(model_complexity=BUNDLED_MODEL_COMPLEXITY)
    else:
        model = mp.solutions.pose.Pose(model_complexity=BUNDLED_MODEL_COMPLEXITY)
    ends, per_frame_ms = [], []
    try:
        for rgb in rgb_frames:
            t0 = time.perf_counter()
            model.process(rgb)
            t1 = time.perf_counter()
            ends.append(t1)
            per_frame_ms.append((t1 - t0) * 1e3)
    finally:
        model.close()
    return rate_per_s(ends[warmup:]), per_frame_ms[warmup:]


def publisher_pass(master, probe, solution, video_path, n_frames, warmup, timeout_s=120, workers=1):
    """Frames/s of the publisher node on the video, from arrival times and header.seq on H_Topic."""
    probe.clear()
    proc = master.start('publisher_%s_w%d' % (solution, workers), [
        script('holistic_publisher.py'), '__name:=bench_publisher', '_source:=' + video_path,
        '_realtime:=false', '_solution:=' + solution, '_parts:=' + SOLUTION_PARTS[solution],
        '_workers:=%d' % workers])
    try:
        proc.wait(timeout_s)
    except subprocess.TimeoutExpired:
        pass
    finally:
        stop_process(proc)
        master.nodes.remove(proc)
    time.sleep(0.3)
    holistic, _, _ = probe.snapshot()
    # seq 1..n_frames are the frames; the node then publishes one "nobody" and exits.
    got = [(t, seq) for t, seq, _, _ in holistic if warmup < seq <= n_frames]
    if len(got) < 2:
        raise RuntimeError('publisher (%s) delivered %d frame messages; see %s' % (
            solution, len(got), os.path.join(master.log_dir, 'publisher_%s_w%d.log' % (solution, workers))))
    return rate_per_s([t for t, _ in got], [s for _, s in got]), len(got)


def measure_throughput(master, probe, frames, solutions=('holistic', 'hands', 'pose'), rounds=2,
                       warmup=10, tmp_dir=None, progress=print):
    """Raw X.process() and the publisher on the same frames, alternated ``rounds`` times.

    Returns:
        list of dicts per solution: raw and publisher frames/s per round, their medians,
        the median of the per-round ratios, raw per-frame ms (all rounds).
    """
    import cv2
    video = write_video(os.path.join(tmp_dir, 'bench_640x480.mp4'), frames)
    rgb_frames = [cv2.cvtColor(f, cv2.COLOR_BGR2RGB) for f in frames]
    out = []
    for solution in solutions:
        raw, pub, ratios, raw_ms, delivered = [], [], [], [], []
        for r in range(rounds):
            raw_fps, ms = raw_pass(solution, rgb_frames, warmup)
            pub_fps, n = publisher_pass(master, probe, solution, video, len(frames), warmup)
            raw.append(raw_fps)
            pub.append(pub_fps)
            ratios.append(pub_fps / raw_fps)
            raw_ms += ms
            delivered.append(n)
            progress('throughput %-8s round %d: raw %.1f frames/s, publisher %.1f frames/s, ratio %.2f'
                     % (solution, r + 1, raw_fps, pub_fps, pub_fps / raw_fps))
        out.append({'solution': solution, 'frames': len(frames), 'warmup_frames': warmup,
                    'raw_fps_rounds': raw, 'publisher_fps_rounds': pub, 'ratio_rounds': ratios,
                    'raw_fps': summarize(raw).median, 'publisher_fps': summarize(pub).median,
                    'ratio': summarize(ratios).median, 'raw_frame_ms': raw_ms,
                    'publisher_messages_timed': delivered})
    return out


def _latency_bundle(data_dir, frames, progress):
    """A pose-only bundle trained on the video's own landmarks (GO) and shifted copies (STOP).

    The benchmark needs a model that says GO for the person and whose required part
    (pose) is absent on a blank frame, so robot control moves and stops with the frames.
    """
    import numpy as np
    from sk_tracking.learning.bundle import Bundle
    from sk_tracking.learning.models_folder import models_dir
    from sk_tracking.perception.layout import Layout
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    from sk_tracking.data.dataset import Dataset
    from sk_tracking.learning.training import train
    layout = Layout(('pose',))
    rows = []
    with LandmarkDetector('holistic', ('pose',)) as detector:
        for image in frames:
            pose = detector.process(image).landmarks['pose']
            if pose is not None:
                rows.append(layout.pack({'pose': pose})[0])
    if len(rows) < 10:
        raise RuntimeError('the benchmark video gave a pose in only %d frames' % len(rows))
    X = np.array(rows)
    shifted = X.copy()
    shifted[:, 1::4] = np.clip(shifted[:, 1::4] + 0.3, 0, 1)  # every y: the person lower in the image
    result = train(Dataset(np.vstack([X, shifted]), np.array(['GO'] * len(X) + ['STOP'] * len(X)), layout,
                           None, {}, ''), algorithms=('lr',))
    Bundle.from_training(result).save(os.path.join(models_dir(data_dir), 'bench'))
    with open(os.path.join(data_dir, 'actions.yaml'), 'w') as f:
        f.write('mapping:\n  GO: {action: GO, min_probability: 0.0}\n  STOP: {action: STOP, min_probability: 0.0}\n')
    progress('latency: bundle trained on %d real pose frames of the video' % len(X))


def latency_run(master, probe, video_path, n_frames, start_frame, fps, duration_s, warmup_s, phase_s, consumers, tag,
                solution='holistic', workers=1):
    """One feeder -> publisher -> detector -> robot control run; returns the raw samples."""
    probe.clear()
    data_dir = os.path.join(master.log_dir, 'data')
    master.start('publisher_' + tag, [script('holistic_publisher.py'), '__name:=bench_publisher',
                                      '_source:=topic:' + IMAGE_TOPIC, '_solution:=' + solution,
                                      '_parts:=' + SOLUTION_PARTS[solution], '_workers:=%d' % workers])
    master.start('detector_' + tag, [script('detector.py'), '__name:=bench_detector', '_model:=bench',
                                     '_data_dir:=' + data_dir, '_threshold:=0.0', '_smoothing_frames:=1',
                                     '_actions:=' + os.path.join(data_dir, 'actions.yaml')])
    master.start('robot_control_' + tag, [script('robot_control.py'), '__name:=bench_robot_control',
                                          '_cmd_vel_topics:=[cmd_vel]'])
    for i in range(consumers):
        master.start('consumer%d_%s' % (i, tag), [os.path.abspath(__file__), 'consume'])
    wait_warmed_up(os.path.join(master.log_dir, 'publisher_%s.log' % tag))
    sent_log = os.path.join(master.log_dir, 'sent_%s.json' % tag)
    feeder = master.start('feeder_' + tag, [os.path.abspath(__file__), 'feed', '--video', video_path,
                                            '--frames', str(n_frames), '--start-frame', str(start_frame), '--fps', str(fps), '--duration-s',
                                            str(duration_s), '--warmup-s', str(warmup_s), '--phase-s',
                                            str(phase_s), '--log', sent_log])
    try:
        feeder.wait(duration_s + warmup_s + 90)
    except subprocess.TimeoutExpired:
        raise RuntimeError('feeder did not finish; see %s' % master.log_dir)
    time.sleep(0.5)
    # Snapshot before stopping: a stopping publisher sends "nobody" stamped now, not a frame.
    holistic, gestures, twists = probe.snapshot()
    master.stop_nodes()
    with open(sent_log) as f:
        sent = json.load(f)['sent']
    # Only messages carrying a sent frame's stamp count (the idle "nobody" has its own).
    stamps = {round(stamp, 6) for stamp, _ in sent}
    holistic = [h for h in holistic if round(h[2], 6) in stamps]
    gestures = [g for g in gestures if round(g[1], 6) in stamps]
    return sent, holistic, gestures, twists


def wait_warmed_up(log_path, timeout_s=180.0):
    """Waits until the publisher's log says MediaPipe is warmed up (workers take seconds to start)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with open(log_path) as f:
            if 'warmed up' in f.read():
                return
        time.sleep(0.2)
    raise RuntimeError('the publisher did not warm up within %.0f s; see %s' % (timeout_s, log_path))


def latency_figures(sent, holistic, gestures, twists):
    """Per-frame latency to H_Topic and gesture, and change -> Twist latency, in ms."""
    if not sent:
        raise RuntimeError('the feeder sent no measured frame')
    t_start = sent[0][0]
    h_ms = [(t - stamp) * 1e3 for t, _, stamp, _ in holistic if stamp >= t_start]
    g_ms = [(t - stamp) * 1e3 for t, stamp, _ in gestures if stamp >= t_start]
    changes = [sent[i] for i in range(1, len(sent)) if sent[i][1] != sent[i - 1][1]]
    twist_s, missed = transition_latencies(
        changes, twists, lambda state, linear_x: (linear_x > 0) if state == PERSON else (linear_x == 0.0))
    stamps_seen = {round(stamp, 6) for _, _, stamp, _ in holistic if stamp >= t_start}
    return {'samples_ms': {'frame -> H_Topic': h_ms, 'frame -> gesture': g_ms,
                           'change -> Twist': [s * 1e3 for s in twist_s]},
            'changes': len(changes), 'changes_missed': missed, 'frames_sent': len(sent),
            'frames_published': len(stamps_seen),
            'frames_dropped': len(sent) - len(stamps_seen)}


def measure_latency(master, probe, frames_path, n_frames, start_frame, consumer_counts=(0, 1, 2, 4), fps=15.0,
                    duration_s=20.0, warmup_s=4.0, phase_s=0.6, progress=print):
    """Latency of the whole chain with 0, 1, 2 and 4 extra H_Topic consumers."""
    runs = []
    for n in consumer_counts:
        sent, holistic, gestures, twists = latency_run(master, probe, frames_path, n_frames, start_frame, fps, duration_s,
                                                       warmup_s, phase_s, n, 'latency%d' % n)
        fig = latency_figures(sent, holistic, gestures, twists)
        fig['consumers'] = n
        fig['fps'] = fps
        runs.append(fig)
        line = ', '.join('%s p50 %.1f p95 %.1f ms' % (k, summarize(v).median, summarize(v).p95)
                         for k, v in fig['samples_ms'].items() if v)
        progress('latency, %d consumers: %s; %d/%d changes missed' % (n, line, fig['changes_missed'],
                                                                        fig['changes']))
    return runs


def measure_overload(master, probe, frames_path, n_frames, start_frame, fps=60.0, duration_s=20.0, warmup_s=4.0,
                     progress=print):
    """Frames at ``fps`` (above inference): latency over time and dropped frames."""
    sent, holistic, gestures, twists = latency_run(master, probe, frames_path, n_frames, start_frame, fps, duration_s,
                                                   warmup_s, 0, 0, 'overload')
    t_start = sent[0][0]
    points = [(stamp - t_start, (t - stamp) * 1e3) for t, _, stamp, _ in holistic if stamp >= t_start]
    fig = latency_figures(sent, holistic, gestures, twists)
    fig.update({'fps': fps, 'times_s': [p[0] for p in points], 'latency_ms': [p[1] for p in points]})
    progress('overload at %.0f frames/s: %d sent, %d published, %d dropped' % (
        fps, fig['frames_sent'], fig['frames_published'], fig['frames_dropped']))
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    sub = parser.add_subparsers(dest='command', required=True)
    feed = sub.add_parser('feed', help='publish frames on %s' % IMAGE_TOPIC)
    feed.add_argument('--video', required=True)
    feed.add_argument('--frames', type=int, default=120)
    feed.add_argument('--start-frame', type=int, default=0)
    feed.add_argument('--fps', type=float, default=15.0)
    feed.add_argument('--duration-s', type=float, default=20.0)
    feed.add_argument('--warmup-s', type=float, default=3.0)
    feed.add_argument('--phase-s', type=float, default=0.0, help='alternate person/blank (0: person only)')
    feed.add_argument('--log', required=True)
    sub.add_parser('consume', help='a simple H_Topic consumer')
    args, _ = parser.parse_known_args(argv)  # ROS remapping arguments pass through
    if args.command == 'feed':
        feed_main(args)
    else:
        consume_main(args)
    return 0


if __name__ == '__main__':
    sys.exit(main())
