"""Fitting every chosen algorithm on a dataset and choosing the best honestly.

The original project always kept the random forest; :func:`train` scores each pipeline
on held-out rows (split by :mod:`sk_tracking.learning.splits`), optionally cross-validates,
reports per-class precision and recall and a confusion matrix, times each model on one row
at a time, and keeps the cheapest of the equally good (:mod:`sk_tracking.learning.selection`)."""

import collections
import time

import numpy as np

from sk_tracking.learning.algorithms import (DEFAULT_TEST_SIZE, DEFAULT_RANDOM_STATE, DEFAULT_ALGORITHMS,
                                             TrainingError, ALGORITHM_NAMES, parse_algorithms, make_pipeline,
                                             check_params, check_random_state)
from sk_tracking.learning.selection import POLICIES, choose, noise_margin, predict_cost_ms, score_of
from sk_tracking.learning.splits import split_dataset
from sk_tracking.perception.layout import VALUES_PER_LANDMARK, part_problem


#: Fewest rows a class needs to be trained on: one for the training rows, one to test.
MIN_ROWS_PER_CLASS = 2


AlgorithmResult = collections.namedtuple('AlgorithmResult', [
    'name', 'model', 'accuracy', 'precision', 'recall', 'confusion', 'fit_s', 'cv_accuracy', 'predict_ms'])
AlgorithmResult.__doc__ = """One fitted pipeline and its scores on the test rows.

Attributes:
    precision, recall: dict class -> score in [0, 1].
    confusion: int array (n_classes, n_classes), rows true, columns predicted, in
        ``TrainingResult.classes`` order.
    fit_s: wall time of the fit, seconds.
    cv_accuracy: list of per-fold accuracies, or None without cross-validation.
    predict_ms: median wall time of classifying one row (the detector's per-frame cost).
"""


class TrainingResult:
    """Everything one training run found; see :func:`train`.

    Attributes:
        results: OrderedDict name -> :class:`AlgorithmResult`.
        chosen: the name of the algorithm kept (see ``selection``).
        selection: the :class:`~sk_tracking.learning.selection.Selection` that chose it.
        classes: sorted class names.
        split: the :class:`Split` used.
        layout, features: the input layout and feature kind.
        required_parts: parts present in every training row, or every part of the
            layout when none is (see :func:`required_parts`; a live frame without one of
            them cannot be classified like the training data).
    """

    def __init__(self, results, selection, classes, split, layout, features, required_parts, settings):
        self.results = results
        self.selection = selection
        self.chosen = selection.chosen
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
        "n_train": ..., "n_test": ..., "selection": {"policy", "best", "margin", "candidates",
        "reason"}}``; each algorithm also carries its per-class precision and recall, fit
        time, per-frame cost (``predict_ms``) and, with cross-validation, its fold accuracies.
        """
        algorithms = collections.OrderedDict()
        for name, r in self.results.items():
            entry = collections.OrderedDict([
                ('accuracy', r.accuracy),
                ('precision', r.precision),
                ('recall', r.recall),
                ('fit_s', round(r.fit_s, 4)),
                ('predict_ms', round(r.predict_ms, 4)),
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
            ('selection', collections.OrderedDict([
                ('policy', self.selection.policy), ('best', self.selection.best),
                ('margin', round(self.selection.margin, 4)), ('candidates', list(self.selection.candidates)),
                ('reason', self.selection.reason)])),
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
            'predict_ms': round(r.predict_ms, 4),
            'selection_reason': self.selection.reason,
            'split': self.split.kind,
            'split_note': self.split.note,
            'n_train': self.n_train,
            'n_test': self.n_test,
            'all_accuracy': {name: res.accuracy for name, res in self.results.items()},
            'settings': self.settings,
        }

    def table(self):
        """The accuracies and per-frame costs as a text table, the kept one marked with '*'."""
        lines = ['algo  pipeline                     accuracy  cv_mean  fit_s  ms/frame']
        for name, r in self.results.items():
            cv = '%.3f' % np.mean(r.cv_accuracy) if r.cv_accuracy else '-'
            lines.append('%-4s  %-27s  %8.3f  %7s  %5.2f  %8.2f%s' % (
                name, ALGORITHM_NAMES.get(name, name), r.accuracy, cv, r.fit_s, r.predict_ms,
                '  *' if name == self.chosen else ''))
        lines.append('split: %s, %d train / %d test rows%s' % (
            self.split.kind, self.n_train, self.n_test, (' (%s)' % self.split.note) if self.split.note else ''))
        lines.append('kept: %s' % self.selection.reason)
        return '\n'.join(lines)

    def per_class_table(self):
        """Per-class precision and recall of the chosen model."""
        r = self.results[self.chosen]
        lines = ['class                 precision  recall']
        for c in self.classes:
            lines.append('%-20s  %9.3f  %6.3f' % (c, r.precision[c], r.recall[c]))
        return '\n'.join(lines)


def required_parts(X, layout):
    """The parts a frame must carry to be classified like the rows ``X``.

    The parts that are a detection (:func:`sk_tracking.perception.layout.part_problem`
    finds nothing wrong) in every row; when no part is in every row, every part of
    ``layout``: a model always knows what it needs, and a frame without its parts is
    never classified (DESIGN.md: "nobody" is never a class).
    """
    X = np.asarray(X, dtype=np.float64)
    out = []
    for part, size in zip(layout.parts, layout.sizes):
        problems = part_problem(X[:, layout.slice_of(part)].reshape(len(X), size, VALUES_PER_LANDMARK))
        if len(X) and (problems == '').all():
            out.append(part)
    return tuple(out) or tuple(layout.parts)


#: CSV lines named in a refusal of rows that hold nobody (the rest are counted).
SHOWN_LINES = 10


def nobody_rows(dataset, lines=True, drop=False):
    """Refuses (or drops) the rows in which nobody was found; "nobody" is never a class.

    A row holds nobody when no part is a detection (every part all zero or with all
    its landmarks in one point) or when a part is degenerate (see
    :meth:`sk_tracking.perception.layout.Layout.frame_problems`, the check the recorder
    and the detector use too).

    Args:
        dataset: a per-frame :class:`sk_tracking.data.dataset.Dataset`.
        lines: name CSV lines (row ``i`` is line ``i + 2`` of a file
            :func:`sk_tracking.data.dataset.read_dataset` read, before any row was
            left out); False names 0-based rows.
        drop: leave such rows out instead of refusing them.

    Returns:
        (dataset without those rows, number of rows dropped).

    Raises:
        TrainingError: naming the file, the lines and why, when such rows exist and
            ``drop`` is false.
    """
    if dataset.X.shape[1] != dataset.layout.n_values:
        return dataset, 0  # a motion dataset (several frames per row) is checked by its own trainer
    problems = dataset.layout.frame_problems(dataset.X) if len(dataset.X) else np.array([], dtype=str)
    bad = np.flatnonzero(problems != '')
    if not len(bad):
        return dataset, 0
    if not drop:
        where = ('line %d' if lines else 'row %d')
        offset = 2 if lines else 0
        shown = '; '.join((where + ': %s (class %s)') % (i + offset, problems[i], dataset.y[i])
                          for i in bad[:SHOWN_LINES])
        more = ' (and %d more)' % (len(bad) - SHOWN_LINES) if len(bad) > SHOWN_LINES else ''
        raise TrainingError('%s: %d of %d rows hold nobody, refusing to train on them ("nobody" is never a '
                            'class): %s%s; leave them out with --drop-empty, or record again'
                            % (dataset.path or 'the dataset', len(bad), len(problems), shown, more))
    keep = problems == ''
    groups = dataset.groups[keep] if dataset.groups is not None else None
    return dataset._replace(X=dataset.X[keep], y=dataset.y[keep], groups=groups), len(bad)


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


def train(dataset, algorithms=DEFAULT_ALGORITHMS, features='normalised', test_size=DEFAULT_TEST_SIZE,
          random_state=DEFAULT_RANDOM_STATE, split='auto', cv_folds=0, params=None, progress=False,
          selection='cheapest'):
    """Fits every algorithm on the training rows, scores it on the test rows and times it.

    The score is the cross-validated mean accuracy when ``cv_folds`` is given, else the
    test accuracy. With ``selection='cheapest'`` the kept model is the cheapest per frame
    among those within one standard error of the best score (never less than one test
    row); with ``'best'`` it is the highest score. Ties go to the algorithm listed first
    (:func:`sk_tracking.learning.selection.choose`).

    Args:
        dataset: a :class:`Dataset` with at least two classes.
        algorithms: names from :data:`ALGORITHMS`.
        features: 'normalised' or 'raw'.
        test_size, random_state, split: see :func:`split_dataset`.
        cv_folds: 0 for none, else the number of folds (>= 2) of a cross-validation on
            the training rows (grouped by source when the split was).
        params: dict name -> dict of classifier parameters (e.g. ``{'gb': {'n_estimators': 20}}``).
        progress: show a tqdm progress bar on stderr.
        selection: 'cheapest' or 'best' (:data:`~sk_tracking.learning.selection.POLICIES`).

    Returns:
        a :class:`TrainingResult`.

    Raises:
        TrainingError: on rows that hold nobody (:func:`nobody_rows`), fewer than two
            classes, a class with fewer than
            :data:`MIN_ROWS_PER_CLASS` rows, a class missing from the training rows,
            an unknown algorithm, parameters the classifier refuses, a bad split, or an
            unknown selection policy.
    """
    from sklearn.metrics import accuracy_score, confusion_matrix, precision_recall_fscore_support
    from tqdm import tqdm
    algorithms = parse_algorithms(algorithms)
    random_state = check_random_state(random_state)
    params = params or {}
    if selection not in POLICIES:
        raise TrainingError('selection must be one of %s, got %r' % (', '.join(POLICIES), selection))
    nobody_rows(dataset, lines=False)  # never trained on, whoever calls (the trainer names CSV lines first)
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
            fit_s=fit_s, cv_accuracy=cv_scores, predict_ms=predict_cost_ms(model, X_test))
    bar.close()

    scores = collections.OrderedDict((n, score_of(r.accuracy, r.cv_accuracy)) for n, r in results.items())
    margins = {n: noise_margin(r.accuracy, r.cv_accuracy, len(y_test)) for n, r in results.items()}
    chosen = choose(scores, margins, {n: r.predict_ms for n, r in results.items()}, selection)
    settings = {'features': features, 'test_size': test_size, 'random_state': random_state,
                'split': split, 'cv_folds': cv_folds, 'algorithms': list(algorithms),
                'params': {k: v for k, v in params.items() if k in algorithms}, 'selection': selection}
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
