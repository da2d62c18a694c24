"""The user's case (issue #24 item 3): a bag of ``make demo``'s drive, replayed through the
same launch (demo.launch: publisher -> detector with the trained model -> robot control ->
sim.launch following /clock -> the monitor) with ``source:=bag:FILE`` in video time,
drives the recorded path again. (Replayed with ``rosbag play --clock`` instead, two
replays classified 302 of 362 frames and turned +85.7 and +76.8 degrees.)

A quick model is trained as tools/demo.sh does (its labels and video, logistic
regression only); run 1 plays the demo's performance with ``bag:=true`` (H_Topic and odom
recorded by bag_recorder.py inside the lockstep: every frame); run 2 replays that bag. The
base's pose at every frame's time must match within 1 cm and 1 degree, and the monitor's
summary exactly in its counts (frames, gestures: it is in the lockstep too) and within
1 cm and 1 degree in distance and heading.
"""

import json
import os
import subprocess
import sys

import media
import pytest
from test_bag_replay import (TOLERANCE_DEG, TOLERANCE_M, compare_paths, every_stamp, landmark_stamps,  # noqa: F401
                             master, poses, recorded_launch)

from sk_tracking.perception.performance import load_performance
from sk_tracking.perception.video_time import DEFAULT_CLOCK_START_S, VideoClock

pytestmark = pytest.mark.system  # starts programs (roscore, roslaunch, rosbag, training): make test only

ROOT = media.ROOT
PERFORMANCE = os.path.join(ROOT, 'config', 'demo_performance.yaml')
RUN_DEADLINE_S = 900


@pytest.fixture(scope='module')
def model(tmp_path_factory):
    """A model bundle trained on the demo video's labelled frames (tools/demo.sh's step 1-2, one algorithm)."""
    video = media.registry('sports2d_demo.mp4')
    data = tmp_path_factory.mktemp('data')
    for args in (['record', '--source', video, '--roi', '350,0,650,500', '--solution', 'pose', '--labels',
                  os.path.join(ROOT, 'config', 'demo_labels.csv'), '--project', 'demo', '--data-dir', str(data)],
                 ['train', '--csv', str(data / 'demo.csv'), '--data-dir', str(data), '--no-progress',
                  '--algorithms', 'lr']):
        out = subprocess.run([sys.executable, '-m', 'sk_tracking'] + args, capture_output=True, text=True,
                             timeout=600, stdin=subprocess.DEVNULL, cwd=ROOT)
        assert out.returncode == 0, (args[0], out.stdout[-2000:], out.stderr[-2000:])
    return data


def demo_run(env, data, out_dir, source_args):
    """One demo.launch run with its bag recorded into ``out_dir``; (summary, bag, log)."""
    args = ['sk_tracking', 'demo.launch', 'model:=demo', 'data_dir:=%s' % data, 'out_dir:=%s' % out_dir,
            'video_time:=true', 'rviz:=false', 'bag:=true', 'bag_dir:=%s' % (out_dir / 'bag')] + source_args
    bag, log = recorded_launch(env, args, out_dir / 'bag', timeout_s=RUN_DEADLINE_S)
    summary = out_dir / 'summary.json'
    assert summary.exists(), 'the monitor wrote no summary:\n' + log[-3000:]
    return json.loads(summary.read_text()), bag, log


@pytest.mark.timeout(2 * RUN_DEADLINE_S + 600)  # two demo runs and a training, on a busy machine
def test_a_bag_of_the_demo_drive_replays_the_same_path_through_demo_launch(master, model, tmp_path):  # noqa: F811
    env, _ = master
    first, bag1, log = demo_run(env, model, tmp_path / 'run1', ['performance:=' + PERFORMANCE])
    again, bag2, log2 = demo_run(env, model, tmp_path / 'run2', ['source:=bag:%s' % bag1])
    performance = load_performance(PERFORMANCE)
    clock = VideoClock(performance.fps, DEFAULT_CLOCK_START_S)
    stamps = [round(clock.stamp_s(k), 6) for k in range(performance.n_frames + 1)]
    every_stamp(stamps, set(landmark_stamps(bag1)), set(landmark_stamps(bag2)))
    assert abs(first['heading_change_deg']) >= 45.0 and first['distance_m'] >= 1.0, first
    worst_m, worst_deg = compare_paths(poses(bag1), poses(bag2), stamps)
    assert worst_m < TOLERANCE_M and worst_deg < TOLERANCE_DEG, (worst_m, worst_deg, log2[-3000:])
    # The monitor saw the same run: it is in the lockstep (demo_monitor/seen), so it counts
    # every frame and every gesture of both runs, the very same numbers.
    assert again['frames'] == first['frames'] == performance.n_frames + 1, (first['frames'], again['frames'])
    assert again['gestures_seen'] == first['gestures_seen'], (first['gestures_seen'], again['gestures_seen'])
    assert abs(again['distance_m'] - first['distance_m']) < TOLERANCE_M
    assert abs(again['heading_change_deg'] - first['heading_change_deg']) < TOLERANCE_DEG
    print('demo bag replay: %d frames, %.3f m and %+.1f deg recorded, %.3f m and %+.1f deg replayed, worst '
          'pose difference %.2g m, %.2g deg; the monitor counted %d and %d frames, gestures %s and %s'
          % (len(stamps), first['distance_m'], first['heading_change_deg'], again['distance_m'],
             again['heading_change_deg'], worst_m, worst_deg, first['frames'], again['frames'],
             first['gestures_seen'], again['gestures_seen']))
