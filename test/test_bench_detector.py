"""Smoke run of tools/bench_detector.py at a tiny size (the real run is a manual benchmark)."""

import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_benchmark_runs_and_reports_every_algorithm():
    out = subprocess.run([sys.executable, os.path.join(ROOT, 'tools', 'bench_detector.py'), '--rows', '60',
                          '--classes', '3', '--frames', '5', '--set', 'rf.n_estimators=3',
                          '--set', 'gb.n_estimators=3', '--json'],
                         capture_output=True, text=True, timeout=120, check=True).stdout
    report = json.loads(out)
    assert set(report['algorithms']) == {'lr', 'rc', 'rf', 'gb'}
    assert report['values'] == 300 and report['rows'] == 60
    for a in report['algorithms'].values():
        assert a['frame_ms'] > 0 and a['train_s'] >= 0
        assert abs(a['share_of_holistic_frame'] - a['frame_ms'] / 26.0) < 1e-3
        assert a['within_budget'] == (a['frame_ms'] <= 0.05 * 26.0)
