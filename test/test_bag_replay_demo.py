"""The user's case (issue #24 item 3): a bag of ``make demo``'s drive, replayed through the
same launch (demo.launch: publisher -> detector with the trained model -> robot control ->
sim.launch following /clock -> the monitor) with ``source:=bag:FILE`` in video time,
drives the recorded path again. (Replayed with ``rosbag play --clock`` instead, two
replays classified 302 of 362 frames and turned +85.7 and +76.8 degrees.)

A quick model is trained as tools/demo.sh does (its labels and video, logistic
regression only); run 1 plays the demo's performance with ``rosbag record`` of H_Topic and
odom; run 2 replays that bag. The base's pose at every frame's time, and the monitor's
summary (frames, distance, heading), must match within 1 cm and 1 degree.
"""

import json
import os
import subprocess
import sys

import media
import pytest
from test_bag_replay import (TOLERANCE_DEG, TOLERANCE_M, common_stamps, compare_paths, master,  # noqa: F401
                             poses, read_topic, recorded_launch)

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


def demo_run(env, graph, data, out_dir, bag, source_args):
    args = ['sk_tracking', 'demo.launch', 'model:=demo', 'data_dir:=%s' % data, 'out_dir:=%s' % out_dir,
            'video_time:=true', 'rviz:=false'] + source_args
    log = recorded_launch(env, graph, args, bag, ['/H_Topic', '/odom'], timeout_s=RUN_DEADLINE_S)
    summary = out_dir / 'summary.json'
    assert summary.exists(), 'the monitor wrote no summary:\n' + log[-3000:]
    return json.loads(summary.read_text()), log


@pytest.mark.timeout(2 * RUN_DEADLINE_S + 600)  # two demo runs and a training, on a busy machine
def test_a_bag_of_the_demo_drive_replays_the_same_path_through_demo_launch(master, model, tmp_path):  # noqa: F811
    env, graph = master
    first, log = demo_run(env, graph, model, tmp_path / 'run1', tmp_path / 'run1.bag',
                          ['performance:=' + PERFORMANCE])
    again, log2 = demo_run(env, graph, model, tmp_path / 'run2', tmp_path / 'run2.bag',
                           ['source:=bag:%s' % (tmp_path / 'run1.bag')])
    performance = load_performance(PERFORMANCE)
    clock = VideoClock(performance.fps, DEFAULT_CLOCK_START_S)
    stamps = [round(clock.stamp_s(k), 6) for k in range(performance.n_frames + 1)]
    common_stamps(stamps, {round(m.header.stamp.to_sec(), 6) for m in read_topic(tmp_path / 'run1.bag', '/H_Topic')})
    assert abs(first['heading_change_deg']) >= 45.0 and first['distance_m'] >= 1.0, first
    worst_m, worst_deg = compare_paths(poses(tmp_path / 'run1.bag'), poses(tmp_path / 'run2.bag'), stamps)
    assert worst_m < TOLERANCE_M and worst_deg < TOLERANCE_DEG, (worst_m, worst_deg, log2[-3000:])
    # The monitor saw the same run: the same gestures, distance and heading. Its frame count
    # is its own: in video time the monitor is not part of the lockstep, so on a busy machine
    # it can miss a run's first frames before its subscription connects (the fresh-clone run
    # beside two busy loops: 358 of 362 in the recorded run, 362 in the replay). The path
    # above is compared at every frame's time.
    assert abs(again['frames'] - first['frames']) <= max(2, 0.02 * first['frames']), (first['frames'], again['frames'])
    assert set(again['gestures_seen']) == set(first['gestures_seen'])
    assert all(abs(again['gestures_seen'][g] - n) <= max(2, 0.02 * n) for g, n in first['gestures_seen'].items()), (
        first['gestures_seen'], again['gestures_seen'])  # counted by the monitor too (above)
    assert abs(again['distance_m'] - first['distance_m']) < TOLERANCE_M
    assert abs(again['heading_change_deg'] - first['heading_change_deg']) < TOLERANCE_DEG
    print('demo bag replay: %d frames, %.3f m and %+.1f deg recorded, %.3f m and %+.1f deg replayed, worst '
          'pose difference %.2g m, %.2g deg' % (len(stamps), first['distance_m'], first['heading_change_deg'],
                                                 again['distance_m'], again['heading_change_deg'], worst_m, worst_deg))
