"""Training time of the four pipelines against rows and feature sets.

Rows are synthetic landmark frames (augmented copies of one random template person per
class, as tools/bench_detector.py makes them); the pipelines are
``sk_tracking.learning.algorithms.make_pipeline``'s, default settings. Cells run from small to
large per algorithm; a cell whose cost, extrapolated linearly in rows x values from the
largest cell measured so far for that algorithm, exceeds ``cap_s`` is skipped and
reported with its estimate instead of being run.
"""

import time

import numpy as np

from sk_tracking.bench.stats import estimate_cost_s
from sk_tracking.learning.algorithms import DEFAULT_ALGORITHMS, make_pipeline
from sk_tracking.learning.pose_augmentation import augment
from sk_tracking.perception.layout import Layout

#: Feature sets of the grid: name -> parts.
FEATURE_SETS = (('hands', ('right_hand', 'left_hand')),
                ('hands+pose', ('right_hand', 'left_hand', 'pose')),
                ('hands+pose+face', ('right_hand', 'left_hand', 'pose', 'face')))


def synthetic_rows(layout, n_rows, n_classes=5, seed=0):
    """(X, y): n_rows augmented copies of one random template person per class."""
    rng = np.random.default_rng(seed)
    per_class = max(1, n_rows // n_classes)
    X, y = [], []
    for c in range(n_classes):
        template = np.zeros((layout.n_landmarks, 4))
        template[:, :2] = rng.uniform(0.3, 0.7, (layout.n_landmarks, 2))
        template[:, 3] = 0.9
        X.append(augment(template.reshape(1, -1), layout, per_class, rng, jitter=0.02))
        y += ['C%d' % c] * per_class
    return np.vstack(X), np.array(y)


def run_grid(rows=(1000, 5000, 20000), feature_sets=FEATURE_SETS, algorithms=DEFAULT_ALGORITHMS,
             cap_s=90.0, params=None, progress=None):
    """Times ``fit`` for every (feature set, rows, algorithm) cell that fits under the cap.

    Args:
        rows: row counts.
        feature_sets: (name, parts) pairs.
        algorithms: algorithm names of sk_tracking.learning.algorithms.
        cap_s: a cell estimated slower than this is skipped.
        params: dict algorithm -> classifier settings (for tiny smoke runs).
        progress: callable(str) for one line per cell.

    Returns:
        list of dicts: ``features``, ``values``, ``rows``, ``algorithm``, ``fit_s`` (None
        when skipped), ``estimate_s`` (the extrapolation that decided).
    """
    params = params or {}
    cells = []
    measured = {a: [] for a in algorithms}
    order = sorted(((n * Layout(parts).n_values, name, parts, n) for name, parts in feature_sets for n in rows),
                   key=lambda c: c[0])
    for size, name, parts, n in order:
        layout = Layout(parts)
        X, y = synthetic_rows(layout, n)
        for algo in algorithms:
            estimate_s = estimate_cost_s(measured[algo], size)
            cell = {'features': name, 'values': layout.n_values, 'rows': len(X), 'algorithm': algo,
                    'fit_s': None, 'estimate_s': round(estimate_s, 2)}
            if estimate_s <= cap_s:
                pipeline = make_pipeline(algo, layout, **params.get(algo, {}))
                t0 = time.perf_counter()
                pipeline.fit(X, y)
                cell['fit_s'] = time.perf_counter() - t0
                measured[algo].append((size, cell['fit_s']))
            cells.append(cell)
            if progress is not None:
                progress('training %-16s %6d rows %-3s %s' % (name, len(X), algo, '%.2f s' % cell['fit_s']
                         if cell['fit_s'] is not None else 'skipped (estimate %.0f s > cap %.0f s)'
                         % (estimate_s, cap_s)))
    return cells
