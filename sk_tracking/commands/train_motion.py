"""``train-motion --csv NAME.csv``: a motion classifier from a motion dataset, saved as a bundle.

The trainer's machinery (``sk_tracking.learning.training.train``: split by recording source,
per-class scores, the best algorithm kept) with the ``motion`` feature step
(``sk_tracking.motion.MotionFeatures``); the bundle records the window (``window_s``,
``n_frames``) the live recogniser must use.
"""

import os

from sk_tracking import motion
from sk_tracking.core import paths
from sk_tracking.data import project
from sk_tracking.learning import algorithms
from sk_tracking.learning import splits
from sk_tracking.learning import models_folder
from sk_tracking.learning import trainer
from sk_tracking.learning.bundle import BundleError
from sk_tracking.learning.models_folder import models_dir


def register(subparsers):
    p = subparsers.add_parser(
        'train-motion', help='train a motion classifier on a motion dataset (see augment)',
        description='Fits the given algorithms on MotionFeatures of the windows, keeps the best by '
                    'its test accuracy and saves it as DATA_DIR/models/NAME.skbundle.')
    p.add_argument('--csv', required=True, help='motion dataset CSV written by augment')
    p.add_argument('--data-dir', default=project.DEFAULT_DATA_DIR, help='default: %(default)s')
    p.add_argument('--out', default=None, help='bundle path (default: DATA_DIR/models/<csv name>.skbundle)')
    p.add_argument('--allow-outside', action='store_true', help='write the bundle outside the data directory')
    p.add_argument('--replace', action='store_true',
                   help="the bundle may replace another model's (without it, only the one trained on this dataset)")
    p.add_argument('--algorithms', default='lr,rf', help='comma list (lr, rc, rf, gb, mlp; default: %(default)s)')
    p.add_argument('--test-size', type=float, default=algorithms.DEFAULT_TEST_SIZE, help='default: %(default)s')
    p.add_argument('--random-state', type=int, default=algorithms.DEFAULT_RANDOM_STATE, help='default: %(default)s')
    p.add_argument('--split', choices=splits.SPLIT_MODES, default='auto',
                   help='auto: by recorded motion when every class has two, else stratified')
    p.set_defaults(func=run)


def run(args):
    from sk_tracking.commands import CommandError
    out = args.out or os.path.join(models_dir(args.data_dir),
                                   os.path.splitext(os.path.basename(args.csv))[0])
    data_dir = project.expand_data_dir(args.data_dir)
    try:
        # Checked before training: a bad --out costs no fit and leaves nothing, and the
        # bundle never replaces the dataset, a project's file or another model.
        out = models_folder.output_path(out, data_dir, args.allow_outside)
        project.check_outputs([('bundle', out)], data_dir, inputs=[args.csv], replace_hint='--replace',
                              own=[out] if trainer.replaceable_bundle(out, args.csv, args.replace) else [])
    except paths.PathError as exc:
        raise CommandError(str(exc)) from None
    try:
        result, path = motion.train_motion(args.csv, out, algorithms=args.algorithms, test_size=args.test_size,
                                           random_state=args.random_state, split=args.split)
    except (motion.MotionError, algorithms.TrainingError, BundleError) as exc:
        raise CommandError(str(exc)) from None
    print(result.table())
    print()
    print('chosen: %s' % result.chosen)
    print(result.per_class_table())
    print()
    print('bundle: %s' % path)
    return 0
