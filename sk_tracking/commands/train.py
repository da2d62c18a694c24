"""``train --csv FILE``: fit the four pipelines, keep the best as a model bundle."""

import sys
import warnings

from sk_tracking.core import paths
from sk_tracking.data import dataset
from sk_tracking.data import project
from sk_tracking.learning import algorithms as registry
from sk_tracking.learning import splits
from sk_tracking.learning import selection
from sk_tracking.learning import trainer
from sk_tracking.learning import training_rows
from sk_tracking.learning.bundle import BundleError
from sk_tracking.perception.layout import LayoutError, parse_parts


def register(subparsers):
    p = subparsers.add_parser(
        'train', help='train pose classifiers from a dataset CSV and save the best as a bundle',
        description='Fits StandardScaler + LogisticRegression (lr), RidgeClassifier (rc), '
                    'RandomForestClassifier (rf) and GradientBoostingClassifier (gb) on a 70/30 '
                    'split (random_state 1234), prints their accuracies and per-frame costs, and saves '
                    'the cheapest of those within one standard error of the best (--select best: the '
                    'best), with its feature transform, as DATA_DIR/models/NAME.skbundle.')
    p.add_argument('--csv', required=True, help='dataset CSV (its .json metadata is read when present)')
    p.add_argument('--parts', default=None,
                   help='comma list of parts of a CSV without metadata (84 columns could be either hand)')
    p.add_argument('--data-dir', default=project.DEFAULT_DATA_DIR, help='default: %(default)s')
    p.add_argument('--out', default=None, help='bundle path (default: DATA_DIR/models/<csv name>.skbundle)')
    p.add_argument('--report-json', default=None, help='write accuracies, choice and sizes as JSON here')
    p.add_argument('--confusion-png', default=None,
                   help="confusion matrix PNG (default: beside the bundle; '' for none)")
    p.add_argument('--algorithms', default=','.join(registry.DEFAULT_ALGORITHMS),
                   help='comma list from %s (default: %%(default)s)' % ', '.join(registry.ALGORITHMS))
    p.add_argument('--features', choices=registry.FEATURE_KINDS, default='normalised',
                   help='normalised: hands relative to the wrist, pose to the torso, scaled (default); '
                        'raw: the values as recorded')
    p.add_argument('--test-size', type=float, default=registry.DEFAULT_TEST_SIZE, help='default: %(default)s')
    p.add_argument('--random-state', type=int, default=registry.DEFAULT_RANDOM_STATE, help='default: %(default)s')
    p.add_argument('--split', choices=splits.SPLIT_MODES, default='auto',
                   help='auto: by recording source when the metadata lists several, else stratified')
    p.add_argument('--cv', type=int, default=0, metavar='K',
                   help='also K-fold cross-validate on the training rows and choose by the mean')
    p.add_argument('--select', choices=selection.POLICIES, default='cheapest',
                   help='cheapest: the cheapest per frame among the models within one standard error of the '
                        'best score (never less than one test row); best: the best score (default: %(default)s)')
    p.add_argument('--set', action='append', default=[], metavar='ALGO.PARAM=VALUE',
                   help='classifier parameter, e.g. gb.n_estimators=50 (repeatable)')
    p.add_argument('--drop-class', action='append', default=[], metavar='NAME',
                   help='leave the rows of this class out (repeatable); a class with fewer than %d rows '
                        'is refused otherwise' % training_rows.MIN_ROWS_PER_CLASS)
    p.add_argument('--drop-empty', action='store_true',
                   help='leave out rows in which nobody was found (every part all zero, or a part with all '
                        'its landmarks in one point); without it such rows are refused, naming their lines')
    p.add_argument('--replace', action='store_true',
                   help='the bundle may replace another model\'s bundle (without it, only the bundle trained on '
                        'this same dataset is replaced); no output ever replaces the dataset, its metadata, '
                        'another project\'s file or, for the PNG and the report, a bundle')
    p.add_argument('--allow-outside', action='store_true',
                   help='write the bundle, PNG and report outside the data directory')
    p.add_argument('--no-progress', action='store_true', help='no progress bar')
    p.set_defaults(func=run)


def run(args):
    from sk_tracking.commands import CommandError
    try:
        parts = parse_parts(args.parts) if args.parts else None
        params = registry.parse_param_settings(args.set)
        algorithms = registry.parse_algorithms(args.algorithms)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter('always', dataset.DatasetWarning)
            run_ = trainer.train_to_bundle(
                args.csv, project.expand_data_dir(args.data_dir), out=args.out, parts=parts,
                report_json=args.report_json, confusion_png=args.confusion_png, allow_outside=args.allow_outside,
                drop=args.drop_class, drop_empty=args.drop_empty, replace=args.replace, algorithms=algorithms, features=args.features, test_size=args.test_size,
                random_state=args.random_state, split=args.split, cv_folds=args.cv,
                selection=args.select, params=params, progress=not args.no_progress)
    except paths.WriteError as exc:
        raise CommandError(str(exc), status=1) from None
    except (LayoutError, project.DatasetError, registry.TrainingError, BundleError, paths.PathError) as exc:
        raise CommandError(str(exc)) from None
    for warning in caught:  # a repaired dataset (torn last line dropped): one line, not a Python warning
        if issubclass(warning.category, dataset.DatasetWarning):
            print('warning: %s' % warning.message, file=sys.stderr)
        else:  # others (scikit-learn's) as Python shows them
            warnings.showwarning(warning.message, warning.category, warning.filename, warning.lineno)
    result = run_.result
    if run_.dropped_empty:
        print('dropped %d row%s in which nobody was found (--drop-empty)'
              % (run_.dropped_empty, '' if run_.dropped_empty == 1 else 's'))
    print(result.table())
    print()
    print('chosen: %s (required parts: %s)' % (result.chosen, ','.join(result.required_parts)))
    print(result.per_class_table())
    print()
    print('bundle: %s' % run_.bundle_path)
    if run_.confusion_png:
        print('confusion matrix: %s' % run_.confusion_png)
    if run_.report_json:
        print('report: %s' % run_.report_json)
    return 0
