"""``predict --model M (--csv FILE | PATH)``: classify dataset rows or images offline."""

import json
import os
import sys

import numpy as np

from sk_tracking.data import metadata
from sk_tracking.data import project
from sk_tracking.data.dataset import read_dataset, scan
from sk_tracking.data.project import DatasetError
from sk_tracking.learning import bundle as bundles
from sk_tracking.learning.detector import Detector
from sk_tracking.learning.probabilities import top_classes
from sk_tracking.perception.landmark_detector import SOLUTION_PARTS, SOLUTIONS
from sk_tracking.perception.layout import LayoutError, parse_parts


def register(subparsers):
    p = subparsers.add_parser(
        'predict', help='classify the rows of a dataset CSV, or images and video frames, with a bundle',
        description='With --csv: the class and probability of every row, and the accuracy against '
                    'its class column. With PATH (an image, folder or video): MediaPipe runs on every '
                    'frame and each is classified; a frame (or row) missing a part the model needs, '
                    'or in which nobody was found, gets "".')
    p.add_argument('path', nargs='?', help='an image, a folder of images, or a video file')
    p.add_argument('--model', required=True, help='bundle name in DATA_DIR/models, or a path')
    p.add_argument('--csv', default=None, help='a dataset CSV instead of PATH')
    p.add_argument('--parts', default=None,
                   help='parts of a CSV without metadata (default: the model\'s, when the width fits)')
    p.add_argument('--data-dir', default=project.DEFAULT_DATA_DIR, help='default: %(default)s')
    p.add_argument('--allow-outside', action='store_true',
                   help='load a bundle outside the data directory (it can run code when loaded)')
    p.add_argument('--sha256', default=None,
                   help='refuse the bundle unless its checksum (models list --json) is this one')
    p.add_argument('--solution', choices=SOLUTIONS, default=None,
                   help='MediaPipe solution for PATH (default: the smallest that gives the model\'s parts)')
    p.add_argument('--max-frames', type=int, default=None, help='stop after this many frames of PATH')
    p.add_argument('--json', action='store_true', help='print one JSON document')
    p.set_defaults(func=run)


def smallest_solution(parts):
    """The cheapest MediaPipe solution that provides every one of ``parts``."""
    for solution in ('pose', 'hands', 'holistic'):
        if all(p in SOLUTION_PARTS[solution] for p in parts):
            return solution
    return 'holistic'


def csv_parts(bundle, csv_path, parts):
    """The parts to read a CSV with: ``parts`` if given; for a CSV without metadata whose
    width is the bundle's, the bundle's own (84 columns fit either hand, and the bundle
    knows which); else None (the metadata's, or inferred from the width)."""
    if parts is not None or os.path.isfile(metadata.metadata_path(csv_path)):
        return parts
    try:
        header = scan(csv_path, values=False).header  # the one reader, header only
    except DatasetError:
        return None  # read_dataset reports the file's problem
    return bundle.layout.parts if len(header) - 1 == bundle.layout.n_values else None


def predict_csv(bundle, csv_path, parts):
    """Rows of predictions and the accuracy against the CSV's class column.

    A row in which nobody was found (or without a part the model needs: see
    ``Layout.frame_problems``) gets no class (name '', probability 0, and the reason),
    as the live detector gives none; it counts as wrong in the accuracy.
    """
    ds = read_dataset(csv_path, csv_parts(bundle, csv_path, parts))
    X = ds.X[:, bundle.column_index(ds.layout)]
    names, probs = top_classes(bundle.model, X)
    problems = bundle.layout.frame_problems(X, required_parts=bundle.required_parts)
    names = np.where(problems == '', names, '')
    probs = np.where(problems == '', probs, 0.0)
    rows = []
    for i, (n, p, c) in enumerate(zip(names, probs, ds.y)):
        row = {'row': i, 'name': str(n), 'probability': round(float(p), 4), 'class': str(c)}
        if problems[i]:
            row['reason'] = str(problems[i])
        rows.append(row)
    accuracy = float((names == ds.y).mean()) if len(rows) else None
    return rows, accuracy


def predict_media(bundle, path, solution, max_frames):
    """Rows of predictions, one per image or video frame."""
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    from sk_tracking.perception.source_registry import open_source
    detector = Detector(bundle, default_threshold=0.0)
    source = open_source(path)
    still_images = source.still_images
    rows = []
    with source, LandmarkDetector(solution, bundle.layout.parts, static_image_mode=still_images) as mp:
        for frame in source:
            if max_frames is not None and frame.index >= max_frames:
                break
            detection = mp.process(frame.image)
            result = detector.update(mp.layout, detection.landmarks)
            rows.append({'frame': frame.index, 'name': result.name,
                         'probability': round(result.probability, 4), 'reason': result.reason})
    return rows


def run(args):
    from sk_tracking.commands import CommandError
    from sk_tracking.perception.landmark_detector import PerceptionError
    from sk_tracking.perception.sources import SourceError
    if bool(args.csv) == bool(args.path):
        raise CommandError('give either --csv FILE or PATH')
    try:
        bundle = bundles.load(args.model, args.data_dir, allow_outside=args.allow_outside,
                              expected_sha256=args.sha256)
        for warning in bundles.version_warnings(bundle):
            print('warning: %s' % warning, file=sys.stderr)
        accuracy = None
        if args.csv:
            rows, accuracy = predict_csv(bundle, args.csv, parse_parts(args.parts) if args.parts else None)
        else:
            if not os.path.exists(args.path):
                raise CommandError('%s: no such file or folder' % args.path)
            rows = predict_media(bundle, args.path, args.solution or smallest_solution(bundle.layout.parts),
                                 args.max_frames)
    except (bundles.BundleError, LayoutError, DatasetError, PerceptionError, SourceError) as exc:
        raise CommandError(str(exc)) from None
    if args.json:
        print(json.dumps({'model': bundle.path, 'classes': bundle.classes, 'predictions': rows,
                          'accuracy': accuracy}, indent=1))
        return 0
    key = 'row' if args.csv else 'frame'
    for row in rows:
        extra = ('  (class %s)' % row['class']) if 'class' in row else ''
        extra += ('  (%s)' % row['reason']) if row.get('reason') else ''
        print('%s %d: %s %.2f%s' % (key, row[key], row['name'] or '-', row['probability'], extra))
    if accuracy is not None:
        print('accuracy: %.3f on %d rows' % (accuracy, len(rows)))
    return 0
