"""Smoke test of tools/soak.py (the 10-minute soak is ``make soak``, outside make test)."""

import json
import os
import subprocess
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


pytestmark = pytest.mark.system  # starts programs (ROS, Xvfb, commands): make test only, not make test-fast


def test_a_short_soak_samples_every_node_and_passes(tmp_path):
    out = tmp_path / 'soak.json'
    proc = subprocess.run([sys.executable, os.path.join(ROOT, 'tools', 'soak.py'), '--duration-s', '8',
                           '--sample-s', '2', '--warmup-s', '2', '--out', str(out)],
                          capture_output=True, text=True, timeout=180)
    # The verdict's rate and gesture-age limits are real-time figures: make soak judges them
    # on a quiet machine. Here the tool must run, sample and judge consistently on any machine.
    assert proc.returncode in (0, 1), proc.stdout[-2000:] + proc.stderr[-2000:]
    report = json.loads(out.read_text())
    assert report['verdict']['passed'] is (proc.returncode == 0), report['verdict']
    assert len(report['samples']) == 4
    assert set(report['samples'][-1]['rss_mb']) == {'replay', 'detector', 'robot_control', 'listener'}
    assert all(v > 10 for v in report['samples'][-1]['rss_mb'].values())
    assert report['verdict']['gesture_rate_hz'] > 0  # gestures flowed the whole way
