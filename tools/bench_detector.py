#!/usr/bin/env python3
"""Benchmark of the trainer and the detector (a script, not a timed test).

1. Training time of each pipeline (lr, rc, rf, gb, default settings) on ROWS x VALUES of
   synthetic landmark rows (default 5,000 x 300: both hands and the pose).
2. Detector cost per frame for each trained pipeline: ``Detector.update`` (pack, features,
   scaler, classifier, threshold, smoothing) plus building and serialising the Gesture
   message, as ``publish`` would; compared with the 26 ms Holistic frame of DESIGN.md.
3. The demo's own case (``--demo``): the demo's labelled frames recorded from the registry
   video on its crop (as tools/demo.sh records them), the trainer's own choice among the
   four (the cheapest of the equally good), its cost per real frame, and, in the same run,
   MediaPipe Pose's inference on the same crop: the share is against that, not a constant.

    source env.sh && python tools/bench_detector.py [--rows 5000] [--frames 300] [--demo] [--json]
"""

import argparse
import io
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from sk_tracking.bench.training_grid import synthetic_rows  # noqa: E402
from sk_tracking.data.dataset import Dataset  # noqa: E402
from sk_tracking.learning.algorithms import DEFAULT_ALGORITHMS, parse_param_settings
from sk_tracking.learning.bundle import Bundle  # noqa: E402
from sk_tracking.learning.detector import Detector  # noqa: E402
from sk_tracking.learning.training import train
from sk_tracking.perception.layout import DEFAULT_PARTS, Layout  # noqa: E402

HOLISTIC_FRAME_S = 0.026  # DESIGN.md: Holistic(model_complexity=1) on 640x480, 2 cores
BUDGET = 0.05             # the issue: at most 5% of that frame
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEMO_VIDEO = os.path.join(ROOT, '.cache', 'media', 'sports2d_demo.mp4')
DEMO_LABELS = os.path.join(ROOT, 'config', 'demo_labels.csv')
DEMO_ROI = '350,0,650,500'  # tools/demo.sh's ROI


def gesture_bytes(result, source):
    """Builds and serialises the Gesture message the node would publish."""
    from sk_tracking.msg import Gesture
    msg = Gesture()
    msg.name, msg.probability, msg.action, msg.source = result.name, result.probability, result.action, source
    buff = io.BytesIO()
    msg.serialize(buff)
    return buff.getvalue()


def detector_frame_s(bundle, layout, frames, source):
    """Median seconds per frame of ``Detector.update`` plus the Gesture message."""
    detector = Detector(bundle, default_threshold=0.0)
    gesture_bytes(detector.update(layout, frames[0]), source)  # warm-up
    times = []
    for lm in frames:
        t0 = time.perf_counter()
        gesture_bytes(detector.update(layout, lm), source)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def pose_inference_s(video, roi, n_frames):
    """Median seconds of MediaPipe Pose's inference per frame on the video's crop (tracking on)."""
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    from sk_tracking.perception.source_registry import open_source
    times = []
    with LandmarkDetector('pose', parts=('pose',)) as model, open_source(video, roi=roi) as source:
        for frame in source:
            times.append(model.process(frame.image).inference_s)
            if len(times) >= n_frames + 5:
                break
    return statistics.median(times[5:] or times)  # the first frames warm the graph up


def demo_case(frames, inference_frames):
    """The demo's chosen detector against Pose on the demo's crop, in one run."""
    from sk_tracking.data.dataset import read_dataset
    with tempfile.TemporaryDirectory() as data:
        subprocess.run([sys.executable, '-m', 'sk_tracking', 'record', '--source', DEMO_VIDEO, '--roi', DEMO_ROI,
                        '--solution', 'pose', '--labels', DEMO_LABELS, '--project', 'demo', '--data-dir', data],
                       check=True, stdout=subprocess.DEVNULL)
        dataset = read_dataset(os.path.join(data, 'demo.csv'))
    result = train(dataset)
    layout = dataset.layout
    rows = dataset.X[np.random.default_rng(2).choice(len(dataset.X), frames)]
    landmarks = [layout.unpack(row) for row in rows]
    costs = {}
    for name in result.results:
        costs[name] = detector_frame_s(Bundle.from_training(_as_chosen(result, name)), layout, landmarks, name)
    inference = pose_inference_s(DEMO_VIDEO, DEMO_ROI, inference_frames)
    chosen = result.selection.chosen
    return {'rows': len(dataset.X), 'frames': frames, 'inference_frames': inference_frames,
            'pose_inference_ms': round(inference * 1e3, 3), 'chosen': chosen, 'best': result.selection.best,
            'reason': result.selection.reason,
            'algorithms': {name: {'accuracy': round(r.accuracy, 4), 'frame_ms': round(costs[name] * 1e3, 4),
                                  'share_of_inference': round(costs[name] / inference, 4)}
                           for name, r in result.results.items()},
            'chosen_share_of_inference': round(costs[chosen] / inference, 4),
            'within_budget': costs[chosen] <= BUDGET * inference}


def _as_chosen(result, name):
    """The training result with ``name`` as its chosen model (for a bundle of each candidate)."""
    import copy
    other = copy.copy(result)
    other.chosen = name
    return other


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    p.add_argument('--rows', type=int, default=5000)
    p.add_argument('--classes', type=int, default=5)
    p.add_argument('--frames', type=int, default=300, help='frames timed per algorithm')
    p.add_argument('--algorithms', default=','.join(DEFAULT_ALGORITHMS))
    p.add_argument('--set', action='append', default=[], metavar='ALGO.PARAM=VALUE')
    p.add_argument('--demo', action='store_true',
                   help="also the demo's case: its chosen model against Pose on its crop, in this run")
    p.add_argument('--inference-frames', type=int, default=100, help='Pose inferences timed for --demo')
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
        per_frame_s = detector_frame_s(Bundle.from_training(_as_chosen(result, name)), layout, frames, name)
        report['algorithms'][name] = {
            'train_s': round(r.fit_s, 4), 'accuracy': round(r.accuracy, 4),
            'frame_ms': round(per_frame_s * 1e3, 3),
            'share_of_holistic_frame': round(per_frame_s / HOLISTIC_FRAME_S, 4),
            'within_budget': per_frame_s <= BUDGET * HOLISTIC_FRAME_S}
    if args.demo:
        report['demo'] = demo_case(args.frames, args.inference_frames)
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
    if args.demo:
        d = report['demo']
        print("demo: %d rows; Pose on the crop %.1f ms per frame (median, this run)" % (d['rows'], d['pose_inference_ms']))
        for name, a in d['algorithms'].items():
            print('  %-4s  accuracy %.3f  %.3f ms  %5.1f%% of the inference%s' % (
                name, a['accuracy'], a['frame_ms'], 100 * a['share_of_inference'], '  (kept)' if name == d['chosen'] else ''))
        print('  kept: %s; %s 5%%' % (d['reason'], 'within' if d['within_budget'] else 'NOT within'))
    return 0


if __name__ == '__main__':
    sys.exit(main())
