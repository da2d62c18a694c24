"""Small synthetic landmark datasets for the training, bundle and detection tests.

Each class is one random template person (pose landmarks); its rows are the template
plus noise, shifted and scaled a little, so the classes are separable by shape.
"""

import json
import os

import numpy as np

from sk_tracking.data.dataset import Dataset
from sk_tracking.data.dataset_writer import save_dataset
from sk_tracking.learning.pose_augmentation import augment
from sk_tracking.perception.layout import Layout

POSE = Layout(('pose',))


def templates(layout, classes, seed=0):
    """One random template row per class, all parts present."""
    rng = np.random.default_rng(seed)
    out = {}
    for c in classes:
        row = np.zeros((layout.n_landmarks, 4))
        row[:, :2] = rng.uniform(0.3, 0.7, (layout.n_landmarks, 2))
        row[:, 2] = rng.uniform(-0.1, 0.1, layout.n_landmarks)
        row[:, 3] = 0.95
        out[c] = row.ravel()
    return out


def rows(layout=POSE, classes=('GO', 'LEFT', 'STOP'), per_class=30, seed=0, jitter=0.01):
    """(X, y): ``per_class`` augmented rows of each class's template."""
    rng = np.random.default_rng(seed + 100)
    X, y = [], []
    for c, template in templates(layout, classes, seed).items():
        X.append(augment(template[None], layout, per_class, rng, jitter=jitter, shift=0.05, scale=0.1))
        y.extend([c] * per_class)
    return np.vstack(X), np.array(y)


def dataset(layout=POSE, classes=('GO', 'LEFT', 'STOP'), per_class=30, seed=0):
    X, y = rows(layout, classes, per_class, seed)
    return Dataset(X, y, layout, None, {}, '')


def write_project(folder, name='demo', layout=POSE, classes=('GO', 'LEFT', 'STOP'), per_class=30,
                  n_sources=0, with_metadata=True, seed=0):
    """Writes ``<folder>/<name>.csv`` (and its metadata JSON) and returns the CSV path.

    With ``n_sources``, the rows are ordered by source: every source holds
    ``per_class / n_sources`` rows of every class, as successive recording takes would.
    """
    X, y = rows(layout, classes, per_class, seed)
    sources = []
    if n_sources:
        order = []
        per_source = per_class // n_sources
        for s in range(n_sources):
            first = len(order)
            for ci in range(len(classes)):
                order.extend(range(ci * per_class + s * per_source, ci * per_class + (s + 1) * per_source))
            sources.append({'name': 'take%d.mp4' % s, 'first_row': first, 'n_rows': len(order) - first,
                            'classes': {c: per_source for c in classes}})
        X, y = X[order], y[order]
    path = os.path.join(folder, name + '.csv')
    save_dataset(path, X, y, layout)
    if with_metadata:
        meta = {'format': 1, 'project': name, 'parts': list(layout.parts), 'n_values': layout.n_values,
                'classes': {c: int((y == c).sum()) for c in classes}, 'sources': sources,
                'mediapipe_version': '0.10.21', 'created': '2026-01-01T00:00:00Z',
                'updated': '2026-01-01T00:00:00Z'}
        with open(os.path.join(folder, name + '.json'), 'w') as f:
            json.dump(meta, f)
    return path
