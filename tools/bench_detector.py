#!/usr/bin/env python3
"""Benchmark of the trainer and the detector (a script, not a timed test).

1. Training time of each pipeline (lr, rc, rf, gb, default settings) on ROWS x VALUES of
   synthetic landmark rows (default 5,000 x 300: both hands and the pose).
2. Detector cost per frame for each trained pipeline: ``Detector.update`` (pack, features,
   scaler, classifier, threshold, smoothing) plus building and serialising the Gesture
   message, as ``publish`` would; compared with the 26 ms Holistic frame of DESIGN.md.

    source env.sh && python tools/bench_detector.py [--rows 5000] [--frames 300] [--json]
"""

import argparse
import io
import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from sk_tracking.bench.training_grid import synthetic_rows  # noqa: E402
from sk_tracking.data.dataset import Dataset  # noqa: E402
from sk_tracking.learning.algorithms import DEFAULT_ALGORITHMS, parse_param_settings
from sk_tracking.learning.bundle import Bundle  # noqa: E402
from sk_tracking.learning.detection import Detector  # noqa: E402
from sk_tracking.learning.training import train
from sk_tracking.perception.layout import DEFAULT_PARTS, Layout  # noqa: E402

HOLISTIC_FRAME_S = 0.026  # DESIGN.md: Holistic(model_complexity=1) on 640x480, 2 cores
BUDGET = 0.05             # the issue: at most 5% of that frame


def gesture_bytes(result, source):
    """Builds and serialises the Gesture message the node would publish."""
    from sk_tracking.msg import Gesture
    msg = Gesture()
    msg.name, msg.probability, msg.action, msg.source = result.name, result.probability, result.action, source
    buff = io.BytesIO()
    msg.serialize(buff)
    return buff.getvalue()


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--rows', type=int, default=5000)
    p.add_argument('--classes', type=int, default=5)
    p.add_argument('--frames', type=int, default=300, help='frames timed per algorithm')
    p.add_argument('--algorithms', default=','.join(DEFAULT_ALGORITHMS))
    p.add_argument('--set', action='append', default=[], metavar='ALGO.PARAM=VALUE')
    p.add_argument('--json', action='store_true')
    args = p.parse_args(argv)
    layout = Layout(DEFAULT_PARTS)
    X, y = synthetic_rows(layout, args.rows, args.classes)
    result = train(Dataset(X, y, layout, None, {}, ''), algorithms=args.algorithms,
                   params=parse_param_settings(args.set))
    frames = [layout.unpack(row) for row in X[np.random.default_rng(1).choice(len(X), args.frames)]]
    report = {'rows': len(X), 'values': layout.n_values, 'classes': args.classes, 'frames': args.frames,
              'holistic_frame_ms': HOLISTIC_FRAME_S * 1e3, 'algorithms': {}}
    for name, r in result.results.items():
        result.chosen = name
        detector = Detector(Bundle.from_training(result), default_threshold=0.0)
        gesture_bytes(detector.update(layout, frames[0]), name)  # warm-up
        t0 = time.perf_counter()
        for lm in frames:
            gesture_bytes(detector.update(layout, lm), name)
        per_frame_s = (time.perf_counter() - t0) / len(frames)
        report['algorithms'][name] = {
            'train_s': round(r.fit_s, 4), 'accuracy': round(r.accuracy, 4),
            'frame_ms': round(per_frame_s * 1e3, 3),
            'share_of_holistic_frame': round(per_frame_s / HOLISTIC_FRAME_S, 4),
            'within_budget': per_frame_s <= BUDGET * HOLISTIC_FRAME_S}
    if args.json:
        print(json.dumps(report, indent=1))
        return 0
    print('%d rows x %d values, %d classes; detector timed on %d frames' % (
        len(X), layout.n_values, args.classes, args.frames))
    print('algo  train_s  accuracy  frame_ms  of 26 ms  within 5%')
    for name, a in report['algorithms'].items():
        print('%-4s  %7.2f  %8.3f  %8.3f  %9.1f%%  %s' % (name, a['train_s'], a['accuracy'], a['frame_ms'],
                                                       100 * a['share_of_holistic_frame'],
                                                       'yes' if a['within_budget'] else 'NO'))
    print('total training time: %.1f s' % sum(a['train_s'] for a in report['algorithms'].values()))
    return 0


if __name__ == '__main__':
    sys.exit(main())
