"""Training pose classifiers from recorded landmark CSV files.

The original project fitted four scikit-learn pipelines on a 70/30 split with
``random_state=1234``, printed their accuracies and always kept the random forest. This
module keeps those four pipelines and that split, and adds what an honest choice needs:
a stratified split, a split by recording source when the metadata lists sources (frames
of one take are near-duplicates, so a random split overstates accuracy), optional
cross-validation, per-class precision and recall, a confusion matrix, and the choice of
the best pipeline by its score.

Algorithms are a registry (:data:`ALGORITHMS`, name -> factory) so that other models
(an MLP, say) can be added with :func:`register_algorithm` without touching the rest.
"""

import collections
import io
import json
import os
import time

import numpy as np

from sk_tracking.data import dataset as recorded
from sk_tracking.perception.layout import VALUES_PER_LANDMARK, LayoutError

#: The original project's split.
DEFAULT_TEST_SIZE = 0.3
DEFAULT_RANDOM_STATE = 1234

#: Feature kinds (see ``sk_tracking.learning.features.FEATURES``; listed here so that importing
#: this module does not import scikit-learn).
FEATURE_KINDS = ('normalised', 'raw')

#: Algorithms in the order the original project listed them.
DEFAULT_ALGORITHMS = ('lr', 'rc', 'rf', 'gb')


#: One error type for unusable datasets, whichever module reads them.
DatasetError = recorded.DatasetError

#: A dataset CSV was read with a repair (a torn last line dropped).
DatasetWarning = recorded.DatasetWarning

#: Rows of one CSV (see :class:`sk_tracking.data.dataset.Dataset`).
Dataset = recorded.Dataset

#: Fewest rows a class needs to be trained on: one for the training rows, one to test.
MIN_ROWS_PER_CLASS = 2


class TrainingError(ValueError):
    """Training cannot go ahead (too few rows or classes, unknown algorithm)."""


def load_dataset(csv_path, parts=None):
    """Reads a dataset CSV and its metadata: :func:`sk_tracking.data.dataset.read_dataset`."""
    return recorded.read_dataset(csv_path, parts)


def save_dataset(path, X, y, layout):
    """Writes rows in the CSV format (header ``class,x1,...``); for tests and tools.

    The recorder (``sk_tracking.data.dataset``) is the normal writer; this one exists so
    that derived data (augmented rows, synthetic sets) uses the same format.
    """
    import pandas as pd

    from sk_tracking.core.paths import atomic_write
    frame = pd.DataFrame(np.asarray(X, dtype=np.float64), columns=layout.column_names())
    frame.insert(0, 'class', list(y))
    with atomic_write(path, newline='') as f:
        frame.to_csv(f, index=False, float_format='%.6f')
    return path


def augment(X, layout, n_copies, rng, jitter=0.005, shift=0.1, scale=0.15):
    """More rows from few: copies with noisy, shifted and scaled landmarks.

    Each copy moves every present part by one random shift (normalised image units,
    uniform in ±``shift``), scales it about the person's centre by a factor uniform in
    1 ± ``scale`` (the person nearer or further) and adds Gaussian jitter of standard
    deviation ``jitter`` to every x and y. Absent parts stay zero; visibility is kept.

    Args:
        X: array (n_rows, layout.n_values).
        layout: the rows' Layout.
        n_copies: copies per row (the originals are not included).
        rng: a numpy Generator.

    Returns:
        array (n_rows * n_copies, layout.n_values), copies of row i first.
    """
    X = np.asarray(X, dtype=np.float64)
    rows = np.repeat(X, n_copies, axis=0).reshape(len(X) * n_copies, -1, VALUES_PER_LANDMARK)
    present_lm = np.any(rows != 0.0, axis=2)
    xy = rows[:, :, :2]
    counts = np.maximum(present_lm.sum(axis=1, keepdims=True), 1)
    centre = (xy * present_lm[:, :, None]).sum(axis=1) / counts
    factor = 1.0 + rng.uniform(-scale, scale, size=(len(rows), 1, 1))
    offset = rng.uniform(-shift, shift, size=(len(rows), 1, 2))
    moved = (xy - centre[:, None, :]) * factor + centre[:, None, :] + offset
    moved += rng.normal(0.0, jitter, size=moved.shape)
    rows[:, :, :2] = np.where(present_lm[:, :, None], moved, 0.0)
    rows[:, :, 2] *= np.where(present_lm, factor[:, :, 0], 0.0)
    del layout  # the landmark grid is the same for every layout
    return rows.reshape(len(rows), -1)


# --- algorithms ---------------------------------------------------------------------

def _lr(random_state, **params):
    from sklearn.linear_model import LogisticRegression
    return LogisticRegression(max_iter=params.pop('max_iter', 1000), random_state=random_state, **params)


def _rc(random_state, **params):
    from sklearn.linear_model import RidgeClassifier
    return RidgeClassifier(random_state=random_state, **params)


def _rf(random_state, **params):
    from sklearn.ensemble import RandomForestClassifier
    return RandomForestClassifier(random_state=random_state, **params)


def _gb(random_state, **params):
    from sklearn.ensemble import GradientBoostingClassifier
    return GradientBoostingClassifier(random_state=random_state, **params)


def _mlp(random_state, **params):
    # Stands in for the drone report's 1-D CNN over the 21 hand landmarks: a small dense
    # network on the normalised features (also offered to motion training).
    from sklearn.neural_network import MLPClassifier
    params.setdefault('hidden_layer_sizes', (64, 32))
    params.setdefault('max_iter', 800)
    return MLPClassifier(random_state=random_state, **params)


#: name -> factory(random_state, **params) returning an unfitted classifier. Complete at
#: import (``sk_tracking.learning.bundle.TRUSTED_TYPES`` trusts what each of them produces).
ALGORITHMS = collections.OrderedDict([('lr', _lr), ('rc', _rc), ('rf', _rf), ('gb', _gb), ('mlp', _mlp)])

#: name -> description, for ``--help`` and reports.
ALGORITHM_NAMES = {
    'lr': 'LogisticRegression',
    'rc': 'RidgeClassifier',
    'rf': 'RandomForestClassifier',
    'gb': 'GradientBoostingClassifier',
    'mlp': 'MLPClassifier',
}


def register_algorithm(name, factory, description=''):
    """Adds a classifier to :data:`ALGORITHMS` (e.g. ``mlp``).

    Args:
        name: short name used on the command line and in reports.
        factory: callable(random_state, **params) -> unfitted scikit-learn classifier.
        description: a human-readable name.

    For experiments and tests: the package's own algorithms are all listed in
    :data:`ALGORITHMS` above. The bundle loader trusts only the types in
    ``sk_tracking.learning.bundle.TRUSTED_TYPES`` (fixed at import), so a bundle of a classifier
    whose types are not there is refused when loaded.
    """
    ALGORITHMS[name] = factory
    ALGORITHM_NAMES[name] = description or name


def parse_algorithms(value):
    """A tuple of algorithm names from ``"lr,rf"`` or a sequence.

    Raises:
        TrainingError: on an empty list or an unknown name.
    """
    names = [v.strip() for v in value.split(',')] if isinstance(value, str) else [str(v) for v in value]
    names = [n for n in names if n]
    if not names:
        raise TrainingError('no algorithms given: choose from %s' % ', '.join(ALGORITHMS))
    unknown = [n for n in names if n not in ALGORITHMS]
    if unknown:
        raise TrainingError('unknown algorithm %s: choose from %s' % (', '.join(unknown), ', '.join(ALGORITHMS)))
    return tuple(dict.fromkeys(names))


def make_pipeline(algorithm, layout, features='normalised', random_state=DEFAULT_RANDOM_STATE, **params):
    """The report's pipeline (StandardScaler then the classifier), after the features step.

    Args:
        algorithm: a key of :data:`ALGORITHMS`.
        layout: the Layout of the input rows.
        features: 'normalised' or 'raw' (see ``sk_tracking.learning.features``).
        random_state: seed for the classifier (where it has one).
        params: passed to the classifier factory.
    """
    from sklearn.pipeline import Pipeline
    from sklearn.preprocessing import StandardScaler

    from sk_tracking.learning.features import make_features
    if algorithm not in ALGORITHMS:
        raise TrainingError('unknown algorithm %s: choose from %s' % (algorithm, ', '.join(ALGORITHMS)))
    return Pipeline([
        ('features', make_features(features, layout.parts)),
        ('scale', StandardScaler()),
        ('clf', ALGORITHMS[algorithm](random_state, **params)),
    ])


# --- splits ---------------------------------------------------------------------------

Split = collections.namedtuple('Split', ['train', 'test', 'kind', 'note'])
Split.__doc__ = """Row indices of a train/test split; ``kind`` is 'grouped', 'stratified' or 'random'."""

SPLIT_MODES = ('auto', 'grouped', 'stratified', 'random')


def split_dataset(dataset, test_size=DEFAULT_TEST_SIZE, random_state=DEFAULT_RANDOM_STATE, mode='auto'):
    """Splits rows into train and test indices.

    ``auto`` splits by source when the dataset has two or more sources and every class
    then appears on both sides; otherwise it stratifies by class; when a class has too
    few rows to stratify, it splits at random (and says so in ``note``).

    Args:
        dataset: a :class:`Dataset`.
        test_size: fraction of rows (or, grouped, of sources) for the test set, in (0, 1).
        random_state: the seed; the report's 1234 by default.
        mode: one of :data:`SPLIT_MODES`.

    Raises:
        TrainingError: on a bad mode or test size, or a grouped split that cannot be made.
    """
    from sklearn.model_selection import GroupShuffleSplit, train_test_split
    if mode not in SPLIT_MODES:
        raise TrainingError('unknown split %r: choose from %s' % (mode, ', '.join(SPLIT_MODES)))
    if not 0.0 < test_size < 1.0:
        raise TrainingError('test size must be within (0, 1), got %g' % test_size)
    y = dataset.y
    index = np.arange(len(y))
    note = ''
    if mode in ('auto', 'grouped'):
        groups = dataset.groups
        n_groups = 0 if groups is None else len(set(groups))
        if n_groups >= 2:
            # Several tries: a grouped split is only useful if every class is on both sides.
            splitter = GroupShuffleSplit(n_splits=20, test_size=test_size, random_state=random_state)
            classes = set(y)
            for train, test in splitter.split(index, y, groups):
                if set(y[train]) == classes and set(y[test]) == classes:
                    return Split(train, test, 'grouped', '')
            note = 'no split by source puts every class on both sides'
        else:
            note = 'the dataset lists %d source%s' % (n_groups, '' if n_groups == 1 else 's')
        if mode == 'grouped':
            raise TrainingError('cannot split by source: %s' % note)
    if mode in ('auto', 'stratified'):
        counts = collections.Counter(y)
        if min(counts.values()) >= 2 and len(counts) <= test_size * len(y) <= len(y) - len(counts):
            train, test = train_test_split(index, test_size=test_size, random_state=random_state, stratify=y)
            return Split(train, test, 'stratified', note)
        if mode == 'stratified':
            raise TrainingError('cannot stratify: a class has fewer than 2 rows or the test set is too small')
        note = (note + '; ' if note else '') + 'too few rows per class to stratify'
    train, test = train_test_split(index, test_size=test_size, random_state=random_state)
    return Split(train, test, 'random', note)


# --- training -------------------------------------------------------------------------

AlgorithmResult = collections.namedtuple('AlgorithmResult', [
    'name', 'model', 'accuracy', 'precision', 'recall', 'confusion', 'fit_s', 'cv_accuracy'])
AlgorithmResult.__doc__ = """One fitted pipeline and its scores on the test rows.

Attributes:
    precision, recall: dict class -> score in [0, 1].
    confusion: int array (n_classes, n_classes), rows true, columns predicted, in
        ``TrainingResult.classes`` order.
    fit_s: wall time of the fit, seconds.
    cv_accuracy: list of per-fold accuracies, or None without cross-validation.
"""


class TrainingResult:
    """Everything one training run found; see :func:`train`.

    Attributes:
        results: OrderedDict name -> :class:`AlgorithmResult`.
        chosen: the name of the best algorithm.
        classes: sorted class names.
        split: the :class:`Split` used.
        layout, features: the input layout and feature kind.
        required_parts: parts present in every training row (a live frame without one
            of them cannot be classified like the training data).
    """

    def __init__(self, results, chosen, classes, split, layout, features, required_parts, settings):
        self.results = results
        self.chosen = chosen
        self.classes = classes
        self.split = split
        self.layout = layout
        self.features = features
        self.required_parts = required_parts
        self.settings = settings

    @property
    def model(self):
        """The chosen fitted pipeline."""
        return self.results[self.chosen].model

    @property
    def n_train(self):
        return len(self.split.train)

    @property
    def n_test(self):
        return len(self.split.test)

    def report(self):
        """The ``--report-json`` document.

        ``{"algorithms": {name: {"accuracy": ..., ...}}, "chosen": ..., "classes": [...],
        "n_train": ..., "n_test": ...}``; each algorithm also carries its per-class
        precision and recall, fit time and, with cross-validation, its fold accuracies.
        """
        algorithms = collections.OrderedDict()
        for name, r in self.results.items():
            entry = collections.OrderedDict([
                ('accuracy', r.accuracy),
                ('precision', r.precision),
                ('recall', r.recall),
                ('fit_s', round(r.fit_s, 4)),
            ])
            if r.cv_accuracy is not None:
                entry['cv_accuracy'] = r.cv_accuracy
            algorithms[name] = entry
        return collections.OrderedDict([
            ('algorithms', algorithms),
            ('chosen', self.chosen),
            ('classes', list(self.classes)),
            ('n_train', self.n_train),
            ('n_test', self.n_test),
        ])

    def metrics(self):
        """The chosen model's scores and the run's settings, for the bundle."""
        r = self.results[self.chosen]
        return {
            'algorithm': self.chosen,
            'accuracy': r.accuracy,
            'precision': r.precision,
            'recall': r.recall,
            'cv_accuracy': r.cv_accuracy,
            'split': self.split.kind,
            'split_note': self.split.note,
            'n_train': self.n_train,
            'n_test': self.n_test,
            'all_accuracy': {name: res.accuracy for name, res in self.results.items()},
            'settings': self.settings,
        }

    def table(self):
        """The accuracies as a text table, best marked with '*'."""
        lines = ['algo  pipeline                     accuracy  cv_mean  fit_s']
        for name, r in self.results.items():
            cv = '%.3f' % np.mean(r.cv_accuracy) if r.cv_accuracy else '-'
            lines.append('%-4s  %-27s  %8.3f  %7s  %5.2f%s' % (
                name, ALGORITHM_NAMES.get(name, name), r.accuracy, cv, r.fit_s,
                '  *' if name == self.chosen else ''))
        lines.append('split: %s, %d train / %d test rows%s' % (
            self.split.kind, self.n_train, self.n_test, (' (%s)' % self.split.note) if self.split.note else ''))
        return '\n'.join(lines)

    def per_class_table(self):
        """Per-class precision and recall of the chosen model."""
        r = self.results[self.chosen]
        lines = ['class                 precision  recall']
        for c in self.classes:
            lines.append('%-20s  %9.3f  %6.3f' % (c, r.precision[c], r.recall[c]))
        return '\n'.join(lines)


def required_parts(X, layout):
    """Parts present (not all zero) in every row of ``X``."""
    out = []
    for part in layout.parts:
        block = np.asarray(X)[:, layout.slice_of(part)]
        if len(block) and np.any(block != 0.0, axis=1).all():
            out.append(part)
    return tuple(out)


def drop_classes(dataset, names):
    """``dataset`` without the rows of the classes ``names`` (an explicit user choice).

    Raises:
        TrainingError: for a name that is not a class of the dataset.
    """
    names = [str(n) for n in names or ()]
    if not names:
        return dataset
    unknown = sorted(set(names) - set(dataset.y))
    if unknown:
        raise TrainingError('cannot drop class %s: the dataset has classes %s'
                            % (', '.join(unknown), ', '.join(sorted(set(dataset.y)))))
    keep = ~np.isin(dataset.y, names)
    groups = dataset.groups[keep] if dataset.groups is not None else None
    return dataset._replace(X=dataset.X[keep], y=dataset.y[keep], groups=groups)


def check_class_counts(y, minimum=MIN_ROWS_PER_CLASS):
    """Refuses classes with fewer than ``minimum`` rows, naming each with its count.

    A class with one row cannot be both trained on and tested; left in, it ends up on
    one side only and the saved model silently lacks it.

    Raises:
        TrainingError: naming the classes and their counts.
    """
    counts = collections.Counter(y)
    small = sorted((c, n) for c, n in counts.items() if n < minimum)
    if small:
        raise TrainingError('class %s: each class needs at least %d rows to be trained and tested; record '
                            'more, or leave it out explicitly with --drop-class NAME'
                            % (', '.join('%s has %d row%s' % (c, n, '' if n == 1 else 's') for c, n in small),
                               minimum))


def check_params(algorithms, params, random_state=DEFAULT_RANDOM_STATE):
    """Builds each classifier with its parameters and checks them, before any fit.

    Raises:
        TrainingError: naming the algorithm and the parameter scikit-learn refuses
            (an unknown name such as ``rc.foo`` or a value such as ``rc.alpha=-5``).
    """
    for name in algorithms:
        settings = (params or {}).get(name, {})
        if not settings:
            continue
        try:
            estimator = ALGORITHMS[name](random_state, **dict(settings))
            validate = getattr(estimator, '_validate_params', None)
            if validate is not None:  # scikit-learn >= 1.2 checks types and ranges here
                validate()
        except (TypeError, ValueError) as exc:
            raise TrainingError('%s (%s) parameters %s: %s'
                                % (name, ALGORITHM_NAMES.get(name, name),
                                   ', '.join('%s=%r' % kv for kv in settings.items()), exc)) from None


def train(dataset, algorithms=DEFAULT_ALGORITHMS, features='normalised', test_size=DEFAULT_TEST_SIZE,
          random_state=DEFAULT_RANDOM_STATE, split='auto', cv_folds=0, params=None, progress=False):
    """Fits every algorithm on the training rows and scores it on the test rows.

    The best is the one with the highest cross-validated mean accuracy when
    ``cv_folds`` is given, else the highest test accuracy; ties go to the algorithm
    listed first.

    Args:
        dataset: a :class:`Dataset` with at least two classes.
        algorithms: names from :data:`ALGORITHMS`.
        features: 'normalised' or 'raw'.
        test_size, random_state, split: see :func:`split_dataset`.
        cv_folds: 0 for none, else the number of folds (>= 2) of a cross-validation on
            the training rows (grouped by source when the split was).
        params: dict name -> dict of classifier parameters (e.g. ``{'gb': {'n_estimators': 20}}``).
        progress: show a tqdm progress bar on stderr.

    Returns:
        a :class:`TrainingResult`.

    Raises:
        TrainingError: on fewer than two classes, a class with fewer than
            :data:`MIN_ROWS_PER_CLASS` rows, a class missing from the training rows,
            an unknown algorithm, parameters the classifier refuses, or a bad split.
    """
    from sklearn.metrics import accuracy_score, confusion_matrix, precision_recall_fscore_support
    from tqdm import tqdm
    algorithms = parse_algorithms(algorithms)
    params = params or {}
    classes = sorted(set(dataset.y))
    if len(classes) < 2:
        raise TrainingError('need at least two classes to train, found %s' % (classes or 'none'))
    if cv_folds and cv_folds < 2:
        raise TrainingError('cross-validation needs at least 2 folds, got %d' % cv_folds)
    check_class_counts(dataset.y)
    check_params(algorithms, params, random_state)
    the_split = split_dataset(dataset, test_size, random_state, split)
    X_train, y_train = dataset.X[the_split.train], dataset.y[the_split.train]
    X_test, y_test = dataset.X[the_split.test], dataset.y[the_split.test]
    missing = sorted(set(classes) - set(y_train))
    if missing:
        # The saved model would not know these classes at all: refuse rather than drop them.
        raise TrainingError('the %s split put no row of class %s in the training rows (%s); record more '
                            'rows of it, or leave it out explicitly with --drop-class NAME'
                            % (the_split.kind, ', '.join(missing),
                               ', '.join('%s %d' % (c, int((dataset.y == c).sum())) for c in missing)))
    results = collections.OrderedDict()
    bar = tqdm(algorithms, desc='training', unit='model', disable=not progress, leave=False)
    for name in bar:
        bar.set_postfix_str(ALGORITHM_NAMES.get(name, name))
        cv_scores = None
        if cv_folds:
            cv_scores = _cross_validate(name, dataset, the_split, features, random_state, cv_folds,
                                        params.get(name, {}))
        model = make_pipeline(name, dataset.layout, features, random_state, **params.get(name, {}))
        t0 = time.perf_counter()
        try:
            model.fit(X_train, y_train)
        except (TypeError, ValueError) as exc:  # a parameter combination only the fit refuses
            raise TrainingError('%s (%s) cannot be fitted: %s' % (name, ALGORITHM_NAMES.get(name, name), exc)) from None
        fit_s = time.perf_counter() - t0
        y_hat = model.predict(X_test)
        precision, recall, _, _ = precision_recall_fscore_support(
            y_test, y_hat, labels=classes, zero_division=0)
        results[name] = AlgorithmResult(
            name=name, model=model,
            accuracy=float(accuracy_score(y_test, y_hat)),
            precision={c: float(p) for c, p in zip(classes, precision)},
            recall={c: float(r) for c, r in zip(classes, recall)},
            confusion=confusion_matrix(y_test, y_hat, labels=classes),
            fit_s=fit_s, cv_accuracy=cv_scores)
    bar.close()

    def score(name):
        r = results[name]
        return np.mean(r.cv_accuracy) if r.cv_accuracy else r.accuracy
    chosen = max(results, key=score)  # max keeps the first of equal scores
    settings = {'features': features, 'test_size': test_size, 'random_state': random_state,
                'split': split, 'cv_folds': cv_folds, 'algorithms': list(algorithms),
                'params': {k: v for k, v in params.items() if k in algorithms}}
    return TrainingResult(results, chosen, classes, the_split, dataset.layout, features,
                          required_parts(dataset.X, dataset.layout), settings)


def _cross_validate(name, dataset, the_split, features, random_state, folds, params):
    """Per-fold accuracies on the training rows (grouped folds after a grouped split)."""
    from sklearn.model_selection import GroupKFold, StratifiedKFold, cross_val_score
    X, y = dataset.X[the_split.train], dataset.y[the_split.train]
    model = make_pipeline(name, dataset.layout, features, random_state, **params)
    if the_split.kind == 'grouped':
        groups = dataset.groups[the_split.train]
        n = min(folds, len(set(groups)))
        if n < 2:
            raise TrainingError('cross-validation by source needs 2 training sources, found %d' % n)
        cv, kwargs = GroupKFold(n_splits=n), {'groups': groups}
    else:
        smallest = min(collections.Counter(y).values())
        if smallest < folds:
            raise TrainingError('%d-fold cross-validation needs %d rows per class; one class has %d'
                                % (folds, folds, smallest))
        cv, kwargs = StratifiedKFold(n_splits=folds, shuffle=True, random_state=random_state), {}
    return [float(s) for s in cross_val_score(model, X, y, cv=cv, **kwargs)]


def confusion_png_bytes(result, name=None):
    """Draws a confusion matrix (rows true, columns predicted) as PNG bytes.

    Uses matplotlib's Agg canvas directly, so it works without a display and leaves the
    global pyplot backend alone.

    Args:
        result: a :class:`TrainingResult`.
        name: the algorithm to draw; the chosen one by default.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    name = name or result.chosen
    matrix = result.results[name].confusion
    n = len(result.classes)
    size = max(4.0, 0.6 * n + 2.5)
    fig = Figure(figsize=(size, size))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    ax.imshow(matrix, cmap='Blues')
    ax.set_xticks(range(n))
    ax.set_yticks(range(n))
    ax.set_xticklabels(result.classes, rotation=45, ha='right')
    ax.set_yticklabels(result.classes)
    ax.set_xlabel('predicted')
    ax.set_ylabel('true')
    ax.set_title('%s: accuracy %.3f (%s split)' % (name, result.results[name].accuracy, result.split.kind))
    top = matrix.max() if matrix.size else 0
    for i in range(n):
        for j in range(n):
            ax.text(j, i, str(matrix[i, j]), ha='center', va='center',
                    color='white' if matrix[i, j] > top / 2 else 'black')
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format='png')
    return buffer.getvalue()


def save_confusion_png(result, path, name=None):
    """Writes :func:`confusion_png_bytes` to ``path``, whole or not at all."""
    from sk_tracking.core.paths import atomic_write_bytes
    atomic_write_bytes(path, confusion_png_bytes(result, name))
    return path


def parse_param_settings(items):
    """Classifier parameters from ``ALGO.PARAM=VALUE`` strings (``gb.n_estimators=50``).

    Values are read as Python literals (numbers, True/False/None, quoted strings), else
    kept as text.

    Raises:
        TrainingError: on a malformed item or an unknown algorithm.
    """
    import ast
    params = {}
    for item in items or ():
        key, sep, value = str(item).partition('=')
        algo, dot, name = key.strip().partition('.')
        if not sep or not dot or not name:
            raise TrainingError('expected ALGO.PARAM=VALUE, got %r' % item)
        if algo not in ALGORITHMS:
            raise TrainingError('unknown algorithm %s in %r: choose from %s' % (algo, item, ', '.join(ALGORITHMS)))
        try:
            parsed = ast.literal_eval(value.strip())
        except (ValueError, SyntaxError):
            parsed = value.strip()
        params.setdefault(algo, {})[name] = parsed
    return params


TrainingRun = collections.namedtuple('TrainingRun', ['result', 'bundle_path', 'confusion_png', 'report_json'])


def default_bundle_path(data_dir, csv_path):
    """``<data_dir>/models/<csv name>.skbundle``."""
    from sk_tracking.learning.bundle import EXTENSION, models_dir
    return os.path.join(models_dir(data_dir), os.path.splitext(os.path.basename(csv_path))[0] + EXTENSION)


def output_paths(csv_path, data_dir, out=None, report_json=None, confusion_png=None, allow_outside=False):
    """The checked (bundle, confusion PNG or '', report JSON or None) paths of a training run.

    Every path goes through :func:`sk_tracking.core.paths.writable_path` before anything is
    trained or written, so a bad report path leaves no bundle behind.

    Args:
        csv_path: the dataset CSV (names the default bundle).
        data_dir: the data directory; relative paths are taken in it.
        out: bundle path; default :func:`default_bundle_path`; ``.skbundle`` is added
            when missing.
        report_json: path of the report, or None.
        confusion_png: PNG path; None for beside the bundle (``NAME.confusion.png``), ''
            for none.
        allow_outside: accept paths outside ``data_dir`` (``--allow-outside``).

    Raises:
        sk_tracking.core.paths.PathError: naming the first path that cannot be written.
    """
    from sk_tracking.learning.bundle import EXTENSION
    from sk_tracking.core.paths import PathError, writable_path
    out = out or default_bundle_path(data_dir, csv_path)
    if not str(out).endswith(EXTENSION):
        out = str(out) + EXTENSION
    bundle_path = writable_path(out, data_dir, allow_outside, what='bundle')
    if confusion_png is None:
        confusion_png = bundle_path[:-len(EXTENSION)] + '.confusion.png'
    if confusion_png:
        confusion_png = writable_path(confusion_png, data_dir, allow_outside, what='confusion matrix PNG')
    if report_json:
        report_json = writable_path(report_json, data_dir, allow_outside, what='report JSON')
    chosen = [p for p in (bundle_path, confusion_png, report_json) if p]
    if len(set(chosen)) != len(chosen):
        raise PathError('the bundle, the confusion matrix and the report must be three different files, got %s'
                        % ', '.join(chosen))
    return bundle_path, confusion_png, report_json


def write_outputs(files):
    """Writes ``[(path, bytes), ...]`` in order; when one fails, removes the ones written before.

    Raises:
        sk_tracking.core.paths.PathError: naming the file that could not be written.
    """
    from sk_tracking.core.paths import PathError, atomic_write_bytes
    done = []
    try:
        for path, data in files:
            existed = os.path.exists(path)
            atomic_write_bytes(path, data)
            done.append((path, existed))
    except PathError:
        for path, existed in done:
            if not existed:
                os.remove(path)
        raise


def train_to_bundle(csv_path, data_dir, out=None, parts=None, report_json=None, confusion_png=None,
                    allow_outside=False, drop=(), **train_kwargs):
    """Loads a CSV, trains, and writes the bundle, the confusion-matrix PNG and the report.

    The trainer command and the trainer node both call this. The output paths are
    checked first (:func:`output_paths`), the PNG and the report are made in memory
    after training, and the three files are written last: a failure at any step leaves
    none of them new.

    Args:
        csv_path: the dataset CSV.
        data_dir: the data directory (the bundle goes to ``<data_dir>/models`` by default).
        out, report_json, confusion_png, allow_outside: see :func:`output_paths`.
        parts: parts of a bare CSV (see :func:`load_dataset`).
        drop: class names to leave out (see :func:`drop_classes`).
        train_kwargs: passed to :func:`train`.

    Returns:
        a :class:`TrainingRun`.

    Raises:
        DatasetError, TrainingError, sk_tracking.learning.bundle.BundleError,
        sk_tracking.core.paths.PathError.
    """
    from sk_tracking.learning.bundle import Bundle
    bundle_path, confusion_png, report_json = output_paths(csv_path, data_dir, out, report_json,
                                                           confusion_png, allow_outside)
    dataset = drop_classes(load_dataset(csv_path, parts), drop)
    result = train(dataset, **train_kwargs)
    extra = []
    if confusion_png:
        extra.append((confusion_png, confusion_png_bytes(result)))
    if report_json:
        extra.append((report_json, (json.dumps(result.report(), indent=2) + '\n').encode('utf-8')))
    bundle_existed = os.path.exists(bundle_path)
    bundle_path = Bundle.from_training(result, source=os.path.abspath(csv_path)).save(bundle_path)
    try:
        write_outputs(extra)
    except Exception:
        if not bundle_existed and os.path.exists(bundle_path):
            os.remove(bundle_path)  # every write completes, or the run leaves nothing new
        raise
    return TrainingRun(result, bundle_path, confusion_png, report_json)


TrainerConfig = collections.namedtuple('TrainerConfig', [
    'csv', 'data_dir', 'out', 'parts', 'report_json', 'algorithms', 'features', 'test_size',
    'random_state', 'split', 'cv_folds', 'confusion_png', 'allow_outside_data_dir'])


def trainer_config(lookup):
    """The trainer node's parameters, validated.

    Parameters: ``csv`` (required; relative paths are taken in ``data_dir``), ``data_dir``
    (default ``~/.ros/sk_tracking``), ``out`` ('' for ``<data_dir>/models/<csv name>``),
    ``parts`` ('' for the metadata's or the width's), ``report_json`` (''),
    ``confusion_png`` ('' for beside the bundle, ``none`` for no PNG),
    ``allow_outside_data_dir`` (false: ``out``, ``report_json`` and ``confusion_png``
    must resolve inside ``data_dir``), ``algorithms`` ('lr,rc,rf,gb'), ``features``
    ('normalised'), ``test_size`` (0.3), ``random_state`` (1234), ``split`` ('auto'),
    ``cv_folds`` (0).

    Raises:
        sk_tracking.core.params.ParameterError: naming the first bad parameter.
    """
    from sk_tracking.data.dataset import DEFAULT_DATA_DIR, expand_data_dir
    from sk_tracking.perception.layout import parse_parts
    from sk_tracking.core.params import ParameterError, Params, parse_enable, parse_float
    from sk_tracking.core.paths import PathError, check_data_dir

    get = Params(lookup).raw

    data_dir = expand_data_dir(str(get('data_dir', DEFAULT_DATA_DIR)))
    try:
        check_data_dir(data_dir)
    except PathError as exc:
        raise ParameterError('parameter data_dir: %s' % exc) from None
    csv_path = str(get('csv', '')).strip()
    if not csv_path:
        raise ParameterError('parameter csv is required: the dataset CSV to train on')
    csv_path = os.path.join(data_dir, os.path.expanduser(csv_path))
    parts = get('parts', '')
    try:
        parts = parse_parts(parts) if parts not in ('', None, []) else None
    except LayoutError as exc:
        raise ParameterError('parameter parts: %s' % exc) from None
    try:
        algorithms = parse_algorithms(get('algorithms', ','.join(DEFAULT_ALGORITHMS)))
    except TrainingError as exc:
        raise ParameterError('parameter algorithms: %s' % exc) from None
    features = get('features', 'normalised')
    if features not in FEATURE_KINDS:
        raise ParameterError('parameter features must be one of %s, got %r' % (', '.join(FEATURE_KINDS), features))
    split = get('split', 'auto')
    if split not in SPLIT_MODES:
        raise ParameterError('parameter split must be one of %s, got %r' % (', '.join(SPLIT_MODES), split))
    random_state = get('random_state', DEFAULT_RANDOM_STATE)
    cv_folds = get('cv_folds', 0)
    for name, value in (('random_state', random_state), ('cv_folds', cv_folds)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ParameterError('parameter %s must be a whole number >= 0, got %r' % (name, value))
    if cv_folds == 1:
        raise ParameterError('parameter cv_folds must be 0 (none) or >= 2, got 1')
    allow_outside = parse_enable(get('allow_outside_data_dir', False), 'allow_outside_data_dir')
    out = str(get('out', '')).strip() or None
    report = str(get('report_json', '')).strip() or None
    png = str(get('confusion_png', '')).strip()
    png = '' if png.lower() == 'none' else (png or None)
    # Each output path is checked here, so a bad one is a bad parameter (exit 2) before
    # any training, never a failure after the bundle is saved.
    for name, given in (('out', {'out': out}), ('report_json', {'report_json': report}),
                        ('confusion_png', {'confusion_png': png})):
        try:
            output_paths(csv_path, data_dir, allow_outside=allow_outside, **dict({'confusion_png': ''}, **given))
        except PathError as exc:
            raise ParameterError('parameter %s: %s' % (name, exc)) from None
    try:
        bundle_path, png_path, report_path = output_paths(csv_path, data_dir, out, report, png, allow_outside)
    except PathError as exc:
        raise ParameterError('parameters out, report_json, confusion_png: %s' % exc) from None
    return TrainerConfig(
        csv=csv_path, data_dir=data_dir, out=bundle_path, parts=parts, report_json=report_path,
        algorithms=algorithms, features=features,
        test_size=parse_float(get('test_size', DEFAULT_TEST_SIZE), 'test_size', 0.01, 0.99),
        random_state=random_state, split=split, cv_folds=cv_folds, confusion_png=png_path,
        allow_outside_data_dir=allow_outside)
