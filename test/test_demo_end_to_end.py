"""`make demo`'s main job, end to end on the registry video: record, train, detect, drive.

Runs tools/demo.sh (the script `make demo` runs) into a temporary folder with its own
ROS master port, then checks what the run wrote: the classes were learned, and the
performance (config/demo_performance.yaml) replayed in video time drove the path it
plans: forward, a left turn, forward, stop. Video time makes the run the same on any
machine, so the path is asserted, not a frame rate.
"""

import json
import os
import socket
import subprocess

import media
import pytest

from sk_tracking.perception.performance import load_performance


pytestmark = pytest.mark.system  # starts programs (ROS, Xvfb, commands): make test only, not make test-fast


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def test_demo_records_trains_detects_and_drives_the_simulated_base(tmp_path):
    media.registry('sports2d_demo.mp4')
    out = tmp_path / 'demo'
    env = dict(os.environ, SK_DEMO_DIR=str(out), ROS_PORT=str(free_port()),
               ROS_HOME=str(tmp_path / 'ros_home'))
    proc = subprocess.run(['bash', os.path.join(media.ROOT, 'tools', 'demo.sh')], env=env,
                          capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert 'what happened' in proc.stdout
    # The monitor ends the launch as Ctrl-C would (demo.sh no longer filters the banner).
    assert 'REQUIRED process' not in proc.stdout + proc.stderr, proc.stdout[-3000:]

    report = json.loads((out / 'train_report.json').read_text())
    assert sorted(report['classes']) == ['DOWN', 'OUT', 'UP']
    assert report['algorithms'][report['chosen']]['accuracy'] >= 0.8

    summary = json.loads((out / 'summary.json').read_text())
    performance = load_performance(os.path.join(media.ROOT, 'config', 'demo_performance.yaml'))
    # Every frame of the performance, and the publisher's final "nobody".
    assert summary['frames'] == performance.n_frames + 1
    assert {'UP', 'OUT', 'DOWN'} <= set(summary['gestures_seen'])
    assert summary['distance_m'] >= 1.0
    # The held-back frames (the last 30% of each class's time, 30 frames/s): OUT frame 51
    # and 66-69, UP 58-65, DOWN 89-102; a person in each, judged by a model never trained on them.
    assert summary['held_back_frames'] + summary['held_back_nobody'] == 27
    assert summary['held_back_accuracy'] is not None and 'training_accuracy' in summary
    assert (out / 'held_back_misread.png').stat().st_size > 1000
    assert summary['heading_change_deg'] >= 45.0
    segments = {(s['name'], s['start_s']): s for s in summary['segments']}
    assert len(segments) == len(performance.segments)
    for seg in summary['segments']:
        if seg['action'] == 'GO':  # arms up drove forward, most of the planned way
            assert seg['distance_m'] >= 0.6 * seg['planned_distance_m'], seg
        elif seg['action'] == 'LEFT':  # arms out turned left
            assert seg['heading_deg'] >= 0.5 * seg['planned_heading_deg'], seg
        else:  # arms down, person leaves: stopped (a few frames of braking at the start)
            assert seg['distance_m'] < 0.1 and abs(seg['heading_deg']) < 5, seg
    assert (out / 'path.png').stat().st_size > 10000
    assert len(os.listdir(out / 'frames')) >= 2
    assert 'planned' in proc.stdout and 'drove m' in proc.stdout
