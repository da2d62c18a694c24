"""The holistic publisher with a pool of MediaPipe workers, on the registry video's real frames.

In video time, workers:=2 gives the same H_Topic sequence on every run (frame i always goes to
worker i mod 2) and the same frames, stamps and, within a tolerance, landmarks as workers:=1
(each worker tracks every other frame, so the smoothing differs slightly). SIGINT ends the
node and its workers promptly; a worker killed mid-run ends the node with exit 1, a fatal
line naming the worker and an ERROR status on /diagnostics, never a hang.
"""

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest

from media import registry

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PERFORMANCE = os.path.join(ROOT, 'test', 'video_time_performance.yaml')
DEADLINE_S = 240.0  # a whole replay on a busy 2-core machine
STOP_DEADLINE_S = 20.0
# system: starts worker processes and a roscore (make test only, not make test-fast)
pytestmark = pytest.mark.system
#: Bound on the 90th percentile over frames of the largest difference of a visible pose
#: landmark's x or y (normalised image units) between workers:=1 and workers:=2; the
#: median must stay under half of it. The performance cuts between takes, where the two
#: smoothings differ most.
LANDMARK_TOLERANCE = 0.08


def free_port():
    with contextlib.closing(socket.socket(socket.AF_INET, socket.SOCK_STREAM)) as s:
        s.bind(('localhost', 0))
        return s.getsockname()[1]


def wait_for(observe, until, timeout_s, what):
    deadline = time.monotonic() + timeout_s
    seen = observe()
    while not until(seen):
        if time.monotonic() > deadline:
            raise AssertionError('waited %.0f s for %s; last saw %r' % (timeout_s, what, seen))
        time.sleep(0.1)
        seen = observe()
    return seen


@pytest.fixture(scope='module')
def master(tmp_path_factory):
    registry('sports2d_demo.mp4')
    home = str(tmp_path_factory.mktemp('ros'))
    port = free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port, ROS_HOME=home, GLOG_minloglevel='2')
    core = subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT, start_new_session=True)
    try:
        wait_for(lambda: subprocess.run(['rosparam', 'list'], env=env, capture_output=True).returncode, 
                 lambda rc: rc == 0, 60, 'roscore to answer')
        yield env, home
    finally:
        os.killpg(core.pid, signal.SIGINT)
        core.wait(30)


def node(env, home, name, argv):
    log = open(os.path.join(home, name + '.log'), 'w')
    return subprocess.Popen([sys.executable] + argv, env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


def stop(proc):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(STOP_DEADLINE_S)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def lines(path):
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [json.loads(line) for line in f if line.endswith('\n')]


def children(pid):
    """Process ids whose parent is ``pid``."""
    found = []
    for entry in os.listdir('/proc'):
        if entry.isdigit():
            try:
                with open('/proc/%s/stat' % entry) as f:
                    fields = f.read().rsplit(')', 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry))
    return found


def alive(pid):
    try:
        with open('/proc/%d/stat' % pid) as f:
            return f.read().rsplit(')', 1)[1].split()[0] != 'Z'
    except OSError:
        return False


@contextlib.contextmanager
def publisher(master, tag, workers, source, extra=()):
    """The recorder and the publisher (video time, acknowledged by the recorder); yields (proc, out, log)."""
    env, home = master
    out = os.path.join(home, tag + '.jsonl')
    recorder = node(env, home, tag + '_record', [os.path.join(ROOT, 'test', 'holistic_record_node.py'),
                                                 '_out:=' + out, '__name:=holistic_record'])
    pub = node(env, home, tag, [os.path.join(ROOT, 'scripts', 'holistic_publisher.py'), '__name:=mediapipe',
                                '_source:=' + source, '_solution:=holistic', '_video_time:=true',
                                '_workers:=%d' % workers, '_sync_topics:=/holistic_record/ack',
                                '_sync_timeout_s:=30'] + list(extra))
    try:
        yield pub, out, os.path.join(home, tag + '.log')
    finally:
        stop(pub)
        stop(recorder)


def replay(master, tag, workers):
    with publisher(master, tag, workers, 'performance:' + PERFORMANCE) as (pub, out, log):
        try:
            rc = pub.wait(DEADLINE_S)
        except subprocess.TimeoutExpired:
            raise AssertionError('the publisher (workers:=%d) did not finish the replay within %.0f s'
                                 % (workers, DEADLINE_S))
        assert rc == 0, open(log).read()[-2000:]
        # the closing "nobody" is the last message: wait until the recorder wrote it
        wait_for(lambda: lines(out), lambda ls: ls and not any(ls[-1]['present']) and
                 ls[-1]['stamp'] > ls[0]['stamp'], 30, 'the closing message on disk')
    messages = [m for m in lines(out) if 'stamp' in m]
    first = messages[0]['stamp']  # the start-up probes carry the stamp before frame 0's
    return [m for m in messages if m['stamp'] > first]


@pytest.fixture(scope='module')
def replays(master):
    return {tag: replay(master, tag, workers) for tag, workers in (('w1', 1), ('w2a', 2), ('w2b', 2))}


def test_two_workers_give_the_same_sequence_on_every_run(replays):
    a, b = replays['w2a'], replays['w2b']
    assert len(a) == len(b) > 50
    for x, y in zip(a, b):
        assert x['stamp'] == y['stamp'] and x['present'] == y['present']
        assert np.allclose(x['h_key'], y['h_key'], atol=1e-6)


def test_two_workers_give_one_workers_frames_stamps_and_landmarks(replays):
    one, two = replays['w1'], replays['w2a']
    assert [m['stamp'] for m in one] == [m['stamp'] for m in two]
    assert np.diff([m['stamp'] for m in one]).min() > 0
    pose = one[0]['parts'].index('pose')
    both = [(x, y) for x, y in zip(one, two) if x['present'][pose] and y['present'][pose]]
    assert len(both) > 0.8 * sum(m['present'][pose] for m in one)
    def pose_of(m):
        start = 4 * sum(21 if p.endswith('hand') else 33 if p == 'pose' else 468 for p in m['parts'][:pose])
        return np.reshape(m['h_key'][start:start + 132], (33, 4)) if m['present'][pose] else None

    def difference(x, y):
        """Largest x or y difference of the pose landmarks both call visible (None: nobody in one)."""
        px, py = pose_of(x), pose_of(y)
        if px is None or py is None:
            return None
        seen = (px[:, 3] > 0.5) & (py[:, 3] > 0.5)
        return np.abs(px[seen, :2] - py[seen, :2]).max() if seen.any() else None

    def median_at(offset):
        found = [difference(one[i], two[i + offset]) for i in range(max(0, -offset), min(len(one), len(two) - offset))]
        return np.median([d for d in found if d is not None])

    diffs = [d for d in (difference(x, y) for x, y in both) if d is not None]
    print('workers 1 vs 2: visible pose x,y difference median %.4f, p90 %.4f, max %.4f over %d frames; '
          'median against the frame before %.4f, after %.4f'
          % (np.median(diffs), np.percentile(diffs, 90), max(diffs), len(diffs), median_at(-1), median_at(1)))
    assert np.median(diffs) < LANDMARK_TOLERANCE / 2 and np.percentile(diffs, 90) < LANDMARK_TOLERANCE
    # each frame's landmarks are closest to one worker's landmarks of the same frame, not a neighbour's
    assert median_at(0) < min(median_at(-1), median_at(1))


def test_sigint_ends_the_publisher_and_its_workers_promptly(master):
    video = registry('sports2d_demo.mp4')
    with publisher(master, 'sigint', 2, video) as (pub, out, log):
        wait_for(lambda: len(lines(out)), lambda n: n >= 5, DEADLINE_S, 'H_Topic messages')
        workers = [pid for pid in children(pub.pid) if alive(pid)]
        assert len(workers) >= 2, 'expected two worker processes, saw %r' % workers
        t0 = time.monotonic()
        pub.send_signal(signal.SIGINT)  # as roslaunch stops a node: the node's own pid only
        rc = pub.wait(STOP_DEADLINE_S)
        assert rc == 0
        wait_for(lambda: [pid for pid in workers if alive(pid)], lambda left: not left, STOP_DEADLINE_S,
                 'the workers to end')
        print('SIGINT to exit with workers gone: %.2f s' % (time.monotonic() - t0))


def test_a_killed_worker_ends_the_publisher_with_exit_1_and_an_error(master):
    video = registry('sports2d_demo.mp4')
    with publisher(master, 'death', 2, video) as (pub, out, log):
        wait_for(lambda: len(lines(out)), lambda n: n >= 5, DEADLINE_S, 'H_Topic messages')
        workers = sorted(pid for pid in children(pub.pid) if alive(pid))
        os.kill(workers[-1], signal.SIGKILL)
        rc = pub.wait(STOP_DEADLINE_S)
        assert rc == 1
        text = open(log).read()
        assert 'detector worker' in text and 'died (exit code -9)' in text, text[-2000:]
        wait_for(lambda: [m for m in lines(out) if 'diagnostic' in m], bool, 10, 'an ERROR status')
