#!/usr/bin/env python3
"""Benchmark of the CSV logger's writer against the original per-message open-append-close.

Writes the same N labelled rows of 300 values (right hand, left hand, pose) twice, into
a temporary folder: once with sk_tracking.data.dataset_writer.DatasetWriter (file kept open,
buffered, flushed every second and on close) and once the original project's way (open
the file in append mode, write one row with csv.writer, close, for every message).
Both files are then read back: zero loss means every row is there with its values.

    python tools/bench_logger.py              # 20000 messages
    python tools/bench_logger.py -n 200 --json

Exit status 1 when the writer loses a row or sustains less than --min-rate messages/s.
"""

import argparse
import csv
import json
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from sk_tracking.data.dataset_writer import DatasetWriter  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402

LAYOUT = Layout(('right_hand', 'left_hand', 'pose'))
CLASSES = ('GO', 'STOP', 'LEFT', 'RIGHT')


def make_rows(n, seed=0):
    """n (class, values) pairs; values are float64 in [0, 1), as MediaPipe's normalised x, y."""
    values = np.random.default_rng(seed).random((n, LAYOUT.n_values))
    return [(CLASSES[i % len(CLASSES)], values[i].tolist()) for i in range(n)]


def write_buffered(path, rows):
    with DatasetWriter(path, LAYOUT, 'benchmark', flush_period_s=1.0) as writer:
        for label, values in rows:
            writer.write(label, values)


def write_open_append_close(path, rows):
    with open(path, 'w', newline='') as f:
        csv.writer(f).writerow(LAYOUT.csv_header())
    for label, values in rows:
        with open(path, mode='a', newline='') as f:
            csv.writer(f, delimiter=',', quotechar='"', quoting=csv.QUOTE_MINIMAL).writerow([label] + values)


def lost_rows(path, rows):
    """Rows missing or different in the file (0: zero loss)."""
    with open(path, newline='') as f:
        got = list(csv.reader(f))[1:]
    lost = abs(len(got) - len(rows))
    for row, (label, values) in zip(got, rows):
        if row[0] != label or [float(v) for v in row[1:]] != values:
            lost += 1
    return lost


def timed(func, path, rows):
    start = time.perf_counter()
    func(path, rows)
    elapsed_s = time.perf_counter() - start
    return {'messages': len(rows), 'seconds': elapsed_s, 'messages_per_s': len(rows) / elapsed_s,
            'lost': lost_rows(path, rows)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('-n', '--messages', type=int, default=20000)
    parser.add_argument('--min-rate', type=float, default=2000.0, help='messages/s the writer must sustain')
    parser.add_argument('--json', action='store_true')
    args = parser.parse_args(argv)
    rows = make_rows(args.messages)
    with tempfile.TemporaryDirectory(prefix='bench_logger_') as tmp:
        buffered = timed(write_buffered, os.path.join(tmp, 'buffered.csv'), rows)
        original = timed(write_open_append_close, os.path.join(tmp, 'original.csv'), rows)
    result = {'values_per_row': LAYOUT.n_values, 'buffered': buffered, 'open_append_close': original,
              'speedup': buffered['messages_per_s'] / original['messages_per_s']}
    ok = buffered['lost'] == 0 and buffered['messages_per_s'] >= args.min_rate
    result['ok'] = ok
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        for name, r in (('DatasetWriter (buffered)', buffered), ('open-append-close', original)):
            print('%-26s %7d messages of %d values in %6.2f s: %8.0f messages/s, %d lost'
                  % (name, r['messages'], LAYOUT.n_values, r['seconds'], r['messages_per_s'], r['lost']))
        print('ratio buffered / open-append-close: %.1fx; %s (needs >= %.0f messages/s, zero loss)'
              % (result['speedup'], 'PASS' if ok else 'FAIL', args.min_rate))
    return 0 if ok else 1


if __name__ == '__main__':
    sys.exit(main())
