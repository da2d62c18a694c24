"""``augment --input REC.csv --project NAME``: motion windows generated from recorded motions.

Input: a per-frame project dataset (``class,x1,...`` and its metadata, as the recorder
writes it) holding a few recorded motions: each run of rows with one class inside one
source is one motion (label the still takes ``still``). Output: the motion dataset
``DATA_DIR/NAME.csv`` and ``DATA_DIR/NAME.json`` (``sk_tracking.motion.save_motion_dataset``):
one row per window of ``--n-frames`` frames over ``--window-s`` seconds, 21 landmarks
of the tracked hand per frame, frames one after the other; the metadata says
``kind: motion``, ``n_frames``, ``window_s``, the generator settings and, per recorded
motion, the rows made from it (``sources``), so training splits by recording.

The output is a new project, or one an earlier ``augment`` generated (metadata ``kind:
motion`` with its ``generator``), which is generated again; it is never the project read,
nor any other project (recorded rows are never replaced by generated ones), and is
refused in one line before anything is generated (``project.check_outputs``).
"""

import os

import numpy as np

from sk_tracking import motion
from sk_tracking.core import paths
from sk_tracking.data import project
from sk_tracking.data.dataset import read_dataset
from sk_tracking.data.metadata import read_metadata
from sk_tracking.data.project import DatasetError
from sk_tracking.motion import augmentation as generator


def register(subparsers):
    p = subparsers.add_parser(
        'augment', help='generate motion windows (cubic Bezier curves) from a few recorded motions',
        description='From each recorded motion (a run of one class in one source of the input CSV) '
                    'makes SAMPLES new ones: a cubic Bezier curve per landmark through the first, '
                    'two sampled and the last frame, many points on it, and a random offset, size, '
                    'speed and jitter per sample; each is set in a window as the live recogniser '
                    'sees it and written as one row of DATA_DIR/PROJECT.csv (+ .json).')
    p.add_argument('--input', required=True, help='recorded per-frame dataset CSV (with its .json when present)')
    p.add_argument('--project', required=True, help='output motion dataset name (DATA_DIR/PROJECT.csv)')
    p.add_argument('--data-dir', default=project.DEFAULT_DATA_DIR, help='default: %(default)s')
    p.add_argument('--allow-outside', action='store_true',
                   help='write project files that resolve (through a symlink) outside the data directory')
    p.add_argument('--parts', default=None, help='parts of an input CSV without metadata')
    p.add_argument('--hand', choices=motion.HAND_CHOICES, default='any', help='tracked hand (default: any)')
    p.add_argument('--fps', type=float, default=30.0, help='frame rate of the recording (default: %(default)s)')
    p.add_argument('--samples', type=int, default=200, help='windows per recorded motion (default: %(default)s)')
    p.add_argument('--window-s', type=float, default=motion.DEFAULT_WINDOW_S, help='default: %(default)s')
    p.add_argument('--n-frames', type=int, default=motion.DEFAULT_N_FRAMES, help='default: %(default)s')
    p.add_argument('--seed', type=int, default=0, help='random seed (default: %(default)s)')
    p.set_defaults(func=run)


def generated_before(json_path):
    """True when ``json_path`` is missing or is the metadata of a dataset ``augment`` generated."""
    if not os.path.exists(json_path):
        return True
    try:
        meta = read_metadata(json_path)
    except DatasetError:
        return False
    return bool(meta) and meta.get('kind') == 'motion' and isinstance(meta.get('generator'), dict)


def run(args):
    from sk_tracking.commands import CommandError
    from sk_tracking.perception.layout import LayoutError, parse_parts
    import math
    from sk_tracking.learning.algorithms import MAX_RANDOM_STATE
    if not 0 < args.fps < math.inf or not 0 < args.window_s < math.inf or args.n_frames < 4 or args.samples < 1:
        raise CommandError('--fps and --window-s must be finite and > 0, --n-frames >= 4, --samples >= 1')
    if not 0 <= args.seed <= MAX_RANDOM_STATE:
        raise CommandError('--seed must be a whole number in [0, %d], got %d' % (MAX_RANDOM_STATE, args.seed))
    try:
        # The output is checked before anything is generated: a bad project costs nothing.
        csv_path, json_path = project.project_paths(args.data_dir, args.project, args.allow_outside)
        # An existing CSV without metadata is recorded rows too (the original project's files).
        regenerate = generated_before(json_path) and (os.path.exists(json_path) or not os.path.exists(csv_path))
        project.check_outputs([('project file', csv_path), ('project metadata', json_path)], args.data_dir,
                              inputs=[args.input], own=[csv_path, json_path] if regenerate else [])
        data = read_dataset(args.input, parse_parts(args.parts) if args.parts else None)
        recordings = generator.recordings_from_dataset(data, args.hand, args.fps)
        rows, labels, groups = generator.generate_windows(
            recordings, args.samples, np.random.default_rng(args.seed), args.window_s, args.n_frames)
        meta = motion.save_motion_dataset(csv_path, rows, labels, {
            'project': args.project, 'window_s': args.window_s,
            'generator': {'method': 'cubic bezier', 'input': args.input, 'samples_per_recording': args.samples,
                          'seed': args.seed, 'fps': args.fps, 'hand': args.hand,
                          'recordings': [{'name': r.name, 'class': r.label, 'n_frames': len(r.frames)}
                                         for r in recordings]}}, groups, json_path)
    except paths.WriteError as exc:
        raise CommandError(str(exc), status=1) from None
    except (DatasetError, LayoutError, motion.MotionError, paths.PathError) as exc:
        raise CommandError(str(exc)) from None
    print('%d recorded motions -> %d windows (%s)' % (
        len(recordings), len(rows), ', '.join('%s %d' % kv for kv in meta['classes'].items())))
    print('dataset: %s' % csv_path)
    return 0
