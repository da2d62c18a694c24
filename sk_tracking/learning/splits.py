"""Train/test splits that do not overstate accuracy: by recording source when the metadata
lists sources (frames of one take are near-duplicates), else stratified by class."""

import collections

import numpy as np

from sk_tracking.learning.algorithms import DEFAULT_TEST_SIZE, DEFAULT_RANDOM_STATE, TrainingError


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
