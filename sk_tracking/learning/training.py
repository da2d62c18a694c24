"""Fitting every chosen algorithm on a dataset and choosing the best honestly.

The original project always kept the random forest; :func:`train` scores each pipeline
on held-out rows (split by :mod:`sk_tracking.learning.splits`), optionally cross-validates,
reports per-class precision and recall and a confusion matrix, times each model on one row
at a time, and keeps the cheapest of the equally good (:mod:`sk_tracking.learning.selection`).
The rows it refuses are :mod:`sk_tracking.learning.training_rows`'s; what it returns is a
:class:`sk_tracking.learning.training_result.TrainingResult`."""

import collections
import time
from typing import Any, Dict, Mapping, Optional, Sequence

from sk_tracking.learning.algorithms import (DEFAULT_TEST_SIZE, DEFAULT_RANDOM_STATE, DEFAULT_ALGORITHMS,
                                             TrainingError, ALGORITHM_NAMES, parse_algorithms, make_pipeline,
                                             check_params, check_random_state)
from sk_tracking.learning.selection import POLICIES, choose, noise_margin, predict_cost_ms, score_of
from sk_tracking.learning.splits import split_dataset
from sk_tracking.learning.training_result import AlgorithmResult, TrainingResult
from sk_tracking.learning.training_rows import check_class_counts, nobody_rows, required_parts


def train(dataset: Any, algorithms: Sequence[str] = DEFAULT_ALGORITHMS, features: str = 'normalised',
          test_size: float = DEFAULT_TEST_SIZE, random_state: int = DEFAULT_RANDOM_STATE, split: str = 'auto',
          cv_folds: int = 0, params: Optional[Mapping[str, Dict[str, Any]]] = None, progress: bool = False,
          selection: str = 'cheapest') -> TrainingResult:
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
        TrainingError: on rows that hold nobody (:func:`~sk_tracking.learning.training_rows.nobody_rows`),
            fewer than two classes, a class with fewer than
            :data:`~sk_tracking.learning.training_rows.MIN_ROWS_PER_CLASS` rows, a class missing from the training rows,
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
    results: Dict[str, AlgorithmResult] = collections.OrderedDict()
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
