"""Smoke run of tools/bench_logger.py at a tiny size (the benchmark itself is not a test)."""

import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def test_bench_logger_smoke_reports_both_writers_without_loss():
    out = subprocess.run([sys.executable, os.path.join(ROOT, 'tools', 'bench_logger.py'), '-n', '50',
                          '--min-rate', '1', '--json'], stdout=subprocess.PIPE, universal_newlines=True,
                         timeout=120, check=True).stdout
    result = json.loads(out)
    assert result['ok'] and result['values_per_row'] == 300
    for key in ('buffered', 'open_append_close'):
        assert result[key]['messages'] == 50 and result[key]['lost'] == 0
    assert result['speedup'] == result['buffered']['messages_per_s'] / result['open_append_close']['messages_per_s']
