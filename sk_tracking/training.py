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
import json
import os
import time
import warnings

import numpy as np

from sk_tracking import dataset as recorded
from sk_tracking.layout import VALUES_PER_LANDMARK, Layout, LayoutError

#: The original project's split.
DEFAULT_TEST_SIZE = 0.3
DEFAULT_RANDOM_STATE = 1234

#: Feature kinds (see ``sk_tracking.features.FEATURES``; listed here so that importing
#: this module does not import scikit-learn).
FEATURE_KINDS = ('normalised', 'raw')

#: Algorithms in the order the original project listed them.
DEFAULT_ALGORITHMS = ('lr', 'rc', 'rf', 'gb')


class DatasetError(ValueError):
    """A CSV or its metadata cannot be used for training. The message says why."""


class DatasetWarning(UserWarning):
    """A dataset CSV was read with a repair (a torn last line dropped)."""


class TrainingError(ValueError):
    """Training cannot go ahead (too few rows or classes, unknown algorithm)."""


Dataset = collections.namedtuple('Dataset', ['X', 'y', 'layout', 'groups', 'metadata', 'path'])
Dataset.__doc__ = """Rows of one CSV.

Attributes:
    X: float64 array (n_rows, layout.n_values).
    y: array of class names (str), one per row.
    layout: the Layout of the value columns.
    groups: array of source names per row (for grouped splits), or None.
    metadata: the metadata dict (empty for a bare CSV).
    path: the CSV path ('' when built in memory).
"""


def metadata_path(csv_path):
    """The metadata JSON beside a dataset CSV (``demo.csv`` -> ``demo.json``)."""
    return os.path.splitext(csv_path)[0] + '.json'


def load_dataset(csv_path, parts=None):
    """Reads a dataset CSV and, when present, its metadata JSON.

    Args:
        csv_path: a CSV with header ``class,x1,y1,z1,v1,...``.
        parts: the parts of the value columns; needed for a bare CSV whose width fits
            several layouts (84 values is either hand). With metadata, it must agree.

    Returns:
        a :class:`Dataset`.

    Raises:
        DatasetError: on a missing file, a bad header, non-numeric values, a width that
            fits no layout or disagrees with the metadata, or sources that do not fit
            the rows.
    """
    import pandas as pd
    if not os.path.isfile(csv_path):
        raise DatasetError('%s: no such file' % csv_path)
    if os.path.getsize(csv_path) == 0:
        raise DatasetError('%s: the file is empty (no header, no rows)' % csv_path)
    try:
        frame = pd.read_csv(csv_path, nrows=0)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise DatasetError('%s: not a readable CSV (%s)' % (csv_path, exc)) from None
    if len(frame.columns) == 0 or frame.columns[0] != 'class':
        raise DatasetError('%s: the first column must be "class", got %r'
                           % (csv_path, frame.columns[0] if len(frame.columns) else None))
    n_values = len(frame.columns) - 1
    metadata = {}
    meta_file = metadata_path(csv_path)
    if os.path.isfile(meta_file):
        try:
            with open(meta_file) as f:
                metadata = json.load(f)
        except (OSError, ValueError) as exc:
            raise DatasetError('%s: unreadable metadata (%s)' % (meta_file, exc)) from None
    try:
        if metadata.get('parts'):
            layout = Layout.from_width(n_values, metadata['parts'])
            if parts is not None and Layout(parts) != layout:
                raise DatasetError('%s: --parts %s disagree with the metadata, which says %s'
                                   % (csv_path, ','.join(Layout(parts).parts), ','.join(layout.parts)))
        else:
            layout = Layout.from_width(n_values, parts)
    except LayoutError as exc:
        raise DatasetError('%s: %s' % (csv_path, exc)) from None
    expected = layout.column_names()
    if list(frame.columns[1:]) != expected:
        bad = next(i for i, (a, b) in enumerate(zip(frame.columns[1:], expected)) if a != b)
        raise DatasetError('%s: column %d is %r, expected %r'
                           % (csv_path, bad + 2, frame.columns[bad + 1], expected[bad]))
    # Every row is checked before any is used: garbage is refused by line, never trained on.
    problems, torn_line = recorded.row_problems(csv_path)
    if problems:
        shown = '; '.join('line %d: %s' % p for p in problems[:5])
        more = ' (and %d more)' % (len(problems) - 5) if len(problems) > 5 else ''
        raise DatasetError('%s: %d bad rows, refusing to train on them: %s%s (check with "dataset validate")'
                           % (csv_path, len(problems), shown, more))
    if torn_line is not None:
        warnings.warn('%s: line %d: %s' % (csv_path, torn_line, recorded.PARTIAL_LINE), DatasetWarning,
                      stacklevel=2)
    try:
        frame = pd.read_csv(csv_path, keep_default_na=False, dtype={'class': str},
                            nrows=None if torn_line is None else torn_line - 2)
        X = frame.iloc[:, 1:].to_numpy(dtype=np.float64)
    except ValueError as exc:
        raise DatasetError('%s: non-numeric landmark value (%s)' % (csv_path, exc)) from None
    if not np.isfinite(X).all():
        row = int(np.argmax(~np.isfinite(X).all(axis=1)))
        raise DatasetError('%s: data row %d has a missing or non-finite value' % (csv_path, row))
    y = frame['class'].astype(str).to_numpy()
    groups = _groups_from_sources(metadata.get('sources') or [], len(y), csv_path)
    return Dataset(X, y, layout, groups, metadata, csv_path)


def _groups_from_sources(sources, n_rows, csv_path):
    """Per-row source names from the metadata's sources, or None without sources."""
    if not sources:
        return None
    groups = np.array(['<unlisted>'] * n_rows, dtype=object)
    for source in sources:
        try:
            first, count, name = int(source['first_row']), int(source['n_rows']), str(source['name'])
        except (KeyError, TypeError, ValueError):
            raise DatasetError('%s: metadata source %r needs name, first_row and n_rows'
                               % (csv_path, source)) from None
        if first < 0 or count < 0 or first + count > n_rows:
            raise DatasetError('%s: source %s covers rows %d..%d but the CSV has %d rows'
                               % (csv_path, name, first, first + count - 1, n_rows))
        groups[first:first + count] = name
    return groups


def save_dataset(path, X, y, layout):
    """Writes rows in the CSV format (header ``class,x1,...``); for tests and tools.

    The recorder (``sk_tracking.dataset``) is the normal writer; this one exists so
    that derived data (augmented rows, synthetic sets) uses the same format.
    """
    import pandas as pd
    frame = pd.DataFrame(np.asarray(X, dtype=np.float64), columns=layout.column_names())
    frame.insert(0, 'class', list(y))
    frame.to_csv(path, index=False, float_format='%.6f')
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


#: name -> factory(random_state, **params) returning an unfitted classifier.
ALGORITHMS = collections.OrderedDict([('lr', _lr), ('rc', _rc), ('rf', _rf), ('gb', _gb)])

#: name -> description, for ``--help`` and reports.
ALGORITHM_NAMES = {
    'lr': 'LogisticRegression',
    'rc': 'RidgeClassifier',
    'rf': 'RandomForestClassifier',
    'gb': 'GradientBoostingClassifier',
}


def register_algorithm(name, factory, description=''):
    """Adds a classifier to :data:`ALGORITHMS` (e.g. ``mlp``).

    Args:
        name: short name used on the command line and in reports.
        factory: callable(random_state, **params) -> unfitted scikit-learn classifier.
        description: a human-readable name.

    The bundle loader only trusts the types in ``sk_tracking.bundle.TRUSTED_TYPES``;
    add the classifier's type there with ``sk_tracking.bundle.trust_type``.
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
        features: 'normalised' or 'raw' (see ``sk_tracking.features``).
        random_state: seed for the classifier (where it has one).
        params: passed to the classifier factory.
    """
    from sklearn.pipeline import Pipeline
    from sklearn.preprocessing import StandardScaler

    from sk_tracking.features import make_features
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
        TrainingError: on fewer than two classes, an unknown algorithm or a bad split.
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
    the_split = split_dataset(dataset, test_size, random_state, split)
    X_train, y_train = dataset.X[the_split.train], dataset.y[the_split.train]
    X_test, y_test = dataset.X[the_split.test], dataset.y[the_split.test]
    if len(set(y_train)) < 2:
        raise TrainingError('the training rows hold only one class')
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
        model.fit(X_train, y_train)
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


def save_confusion_png(result, path, name=None):
    """Draws a confusion matrix (rows true, columns predicted) into a PNG file.

    Uses matplotlib's Agg canvas directly, so it works without a display and leaves the
    global pyplot backend alone.

    Args:
        result: a :class:`TrainingResult`.
        path: the PNG to write.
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
    fig.savefig(path, format='png')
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
    from sk_tracking.bundle import EXTENSION, models_dir
    return os.path.join(models_dir(data_dir), os.path.splitext(os.path.basename(csv_path))[0] + EXTENSION)


def train_to_bundle(csv_path, data_dir, out=None, parts=None, report_json=None, confusion_png=None,
                    **train_kwargs):
    """Loads a CSV, trains, and writes the bundle, the confusion-matrix PNG and the report.

    The trainer command and the trainer node both call this.

    Args:
        csv_path: the dataset CSV.
        data_dir: the data directory (the bundle goes to ``<data_dir>/models`` by default).
        out: bundle path; default :func:`default_bundle_path`.
        parts: parts of a bare CSV (see :func:`load_dataset`).
        report_json: path of the ``--report-json`` document, or None.
        confusion_png: PNG path; default beside the bundle (``NAME.confusion.png``);
            '' for none.
        train_kwargs: passed to :func:`train`.

    Returns:
        a :class:`TrainingRun`.

    Raises:
        DatasetError, TrainingError, sk_tracking.bundle.BundleError.
    """
    from sk_tracking.bundle import EXTENSION, Bundle
    dataset = load_dataset(csv_path, parts)
    result = train(dataset, **train_kwargs)
    out = out or default_bundle_path(data_dir, csv_path)
    bundle_path = Bundle.from_training(result, source=os.path.abspath(csv_path)).save(out)
    if confusion_png is None:
        confusion_png = bundle_path[:-len(EXTENSION)] + '.confusion.png'
    if confusion_png:
        save_confusion_png(result, confusion_png)
    if report_json:
        folder = os.path.dirname(os.path.abspath(report_json))
        os.makedirs(folder, exist_ok=True)
        with open(report_json, 'w') as f:
            json.dump(result.report(), f, indent=2)
            f.write('\n')
    return TrainingRun(result, bundle_path, confusion_png, report_json)


TrainerConfig = collections.namedtuple('TrainerConfig', [
    'csv', 'data_dir', 'out', 'parts', 'report_json', 'algorithms', 'features', 'test_size',
    'random_state', 'split', 'cv_folds'])


def trainer_config(lookup):
    """The trainer node's parameters, validated.

    Parameters: ``csv`` (required; relative paths are taken in ``data_dir``), ``data_dir``
    (default ``~/.ros/sk_tracking``), ``out`` ('' for ``<data_dir>/models/<csv name>``),
    ``parts`` ('' for the metadata's or the width's), ``report_json`` (''), ``algorithms``
    ('lr,rc,rf,gb'), ``features`` ('normalised'), ``test_size`` (0.3), ``random_state``
    (1234), ``split`` ('auto'), ``cv_folds`` (0).

    Raises:
        sk_tracking.params.ParameterError: naming the first bad parameter.
    """
    from sk_tracking.dataset import DEFAULT_DATA_DIR, expand_data_dir
    from sk_tracking.layout import parse_parts
    from sk_tracking.params import ParameterError, Params, parse_float

    get = Params(lookup).raw

    data_dir = expand_data_dir(str(get('data_dir', DEFAULT_DATA_DIR)))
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
    out = str(get('out', '')).strip()
    report = str(get('report_json', '')).strip()
    return TrainerConfig(
        csv=csv_path, data_dir=data_dir, out=os.path.join(data_dir, out) if out else None, parts=parts,
        report_json=os.path.join(data_dir, report) if report else None, algorithms=algorithms,
        features=features, test_size=parse_float(get('test_size', DEFAULT_TEST_SIZE), 'test_size', 0.01, 0.99),
        random_state=random_state, split=split, cv_folds=cv_folds)
