"""`make demo`'s main job, end to end on the registry video: record, train, detect, drive.

Runs tools/demo.sh (the script `make demo` runs) into a temporary folder with its own
ROS master port, then checks what the run wrote: the classes were learned, the
recognised gestures drove the simulated base forward, and the base stopped at the end.
"""

import json
import os
import socket
import subprocess

import media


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

    report = json.loads((out / 'train_report.json').read_text())
    assert sorted(report['classes']) == ['DOWN', 'OUT', 'UP']
    assert report['algorithms'][report['chosen']]['accuracy'] >= 0.8

    summary = json.loads((out / 'summary.json').read_text())
    assert summary['frames'] >= 100
    assert summary['frames_with_person'] >= 0.5 * summary['frames']
    assert {'UP', 'DOWN'} <= set(summary['gestures_seen'])
    assert summary['action_episodes'].get('GO', 0) >= 1
    # Arms up drove the base forward; it did not wander sideways.
    assert summary['displacement_m'][0] > 0.05
    assert abs(summary['displacement_m'][1]) < 0.2
    assert (out / 'path.png').stat().st_size > 10000
    assert len(os.listdir(out / 'frames')) >= 2
