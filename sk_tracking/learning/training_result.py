"""What one training run found: every algorithm's scores, the one kept, and their reports.

:class:`TrainingResult` is what :func:`sk_tracking.learning.training.train` returns; its
:meth:`~TrainingResult.report` is ``train --report-json``, :meth:`~TrainingResult.metrics`
goes into the bundle, :meth:`~TrainingResult.table` and
:meth:`~TrainingResult.per_class_table` are printed.

This module never imports rospy."""

import collections
from typing import Any, Dict, Mapping, Sequence, Tuple

import numpy as np

from sk_tracking.learning.algorithms import ALGORITHM_NAMES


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
        split: the ``sk_tracking.learning.splits.Split`` used.
        layout, features: the input layout and feature kind.
        required_parts: parts present in every training row, or every part of the
            layout when none is (see :func:`sk_tracking.learning.training_rows.required_parts`; a live frame without one of
            them cannot be classified like the training data).
    """

    def __init__(self, results: Mapping[str, AlgorithmResult], selection: Any, classes: Sequence[str], split: Any,
                 layout: Any, features: str, required_parts: Tuple[str, ...], settings: Dict[str, Any]):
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
    def model(self) -> Any:
        """The chosen fitted pipeline."""
        return self.results[self.chosen].model

    @property
    def n_train(self) -> int:
        return len(self.split.train)

    @property
    def n_test(self) -> int:
        return len(self.split.test)

    def report(self) -> Dict[str, Any]:
        """The ``--report-json`` document.

        ``{"algorithms": {name: {"accuracy": ..., ...}}, "chosen": ..., "classes": [...],
        "n_train": ..., "n_test": ..., "selection": {"policy", "best", "margin", "candidates",
        "reason"}}``; each algorithm also carries its per-class precision and recall, fit
        time, per-frame cost (``predict_ms``) and, with cross-validation, its fold accuracies.
        """
        algorithms: Dict[str, Any] = collections.OrderedDict()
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

    def metrics(self) -> Dict[str, Any]:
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

    def table(self) -> str:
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

    def per_class_table(self) -> str:
        """Per-class precision and recall of the chosen model."""
        r = self.results[self.chosen]
        lines = ['class                 precision  recall']
        for c in self.classes:
            lines.append('%-20s  %9.3f  %6.3f' % (c, r.precision[c], r.recall[c]))
        return '\n'.join(lines)
