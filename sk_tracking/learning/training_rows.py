"""Which rows a training may take: rows that hold nobody, classes too small, classes left out.

:func:`nobody_rows` refuses (or drops) the rows in which nobody was found ("nobody" is
never a class), :func:`check_class_counts` the classes with too few rows to be both
trained and tested, :func:`drop_classes` leaves classes out on the user's word, and
:func:`required_parts` says what a live frame must carry to be classified like the rows.
:func:`sk_tracking.learning.training.train` and the trainer ask them.

This module never imports rospy."""

import collections
from typing import Any, Iterable, Optional, Sequence, Tuple

import numpy as np

from sk_tracking.learning.algorithms import TrainingError
from sk_tracking.perception.layout import VALUES_PER_LANDMARK, Layout, part_problem


#: Fewest rows a class needs to be trained on: one for the training rows, one to test.
MIN_ROWS_PER_CLASS = 2


def required_parts(X: Any, layout: Layout) -> Tuple[str, ...]:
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


def nobody_rows(dataset: Any, lines: bool = True, drop: bool = False) -> Tuple[Any, int]:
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


def drop_classes(dataset: Any, names: Optional[Iterable[str]]) -> Any:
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


def check_class_counts(y: Sequence[str], minimum: int = MIN_ROWS_PER_CLASS) -> None:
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
