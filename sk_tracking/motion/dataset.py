"""Motion datasets: one row per window, in the project's CSV format with its metadata."""

import collections
import json
import os

import numpy as np

from sk_tracking.learning.motion_features import FRAME_LAYOUT, VALUES_PER_FRAME, MotionError, motion_header


#: Motion dataset metadata format.
MOTION_FORMAT = 1


def save_motion_dataset(csv_path, rows, labels, meta, groups=None, json_path=None):
    """Writes a motion dataset: the CSV and its metadata JSON beside it.

    The CSV is the project's format, one row per window: ``class`` then the window's
    ``n_frames`` frames of 21 hand landmarks (x, y, z, visibility), frame after frame,
    with the header ``class,x1,y1,z1,v1,...`` numbering landmarks across frames. The
    JSON (``NAME.json``) records ``kind: "motion"``, ``n_frames``, ``window_s``, the
    classes with their row counts and ``sources`` (name, first_row, n_rows: the rows
    generated from one recorded motion are one source, so splits can keep them apart).

    Args:
        csv_path: the CSV to write (its folder is created).
        rows: array (n_rows, n_frames * 84).
        labels: class name per row.
        meta: extra metadata (``window_s``, ``project``, ``generator`` ...).
        groups: source name per row (rows of one source must be contiguous), or None.
        json_path: the metadata file (default: beside ``csv_path``); the second path of
            ``sk_tracking.data.project.project_paths``, which puts it in the data directory
            when the CSV is a symlink to elsewhere.

    Returns:
        the metadata dict written.
    """
    import datetime
    rows = np.asarray(rows, dtype=np.float64)
    if rows.ndim != 2 or rows.shape[1] % VALUES_PER_FRAME:
        raise MotionError('motion rows must be (n, n_frames * %d), got %s' % (VALUES_PER_FRAME, rows.shape))
    n_frames = rows.shape[1] // VALUES_PER_FRAME
    labels = [str(c) for c in labels]
    import csv

    from sk_tracking.core.paths import atomic_write, atomic_write_text
    csv_existed = os.path.exists(csv_path)
    with atomic_write(csv_path, newline='') as f:  # whole or absent, never half a dataset
        writer = csv.writer(f)
        writer.writerow(motion_header(n_frames))
        for label, row in zip(labels, rows):
            writer.writerow([label] + ['%.6f' % v for v in row])
    sources = []
    if groups is not None:
        start = 0
        groups = list(groups)
        for i in range(1, len(groups) + 1):
            if i == len(groups) or groups[i] != groups[start]:
                sources.append({'name': str(groups[start]), 'first_row': start, 'n_rows': i - start,
                                'classes': dict(collections.Counter(labels[start:i]))})
                start = i
    now = datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ')
    doc = {'format': MOTION_FORMAT, 'kind': 'motion', 'parts': list(FRAME_LAYOUT.parts),
           'n_frames': n_frames, 'n_values': rows.shape[1],
           'classes': dict(sorted(collections.Counter(labels).items())), 'sources': sources,
           'created': now, 'updated': now}
    doc.update(meta)
    try:
        atomic_write_text(json_path or os.path.splitext(csv_path)[0] + '.json', json.dumps(doc, indent=2) + '\n')
    except Exception:
        if not csv_existed:
            os.remove(csv_path)  # a CSV without its metadata is not a motion dataset
        raise
    return doc


def load_motion_dataset(csv_path):
    """Reads a motion dataset into a ``Dataset`` the trainer can use.

    Read with the project's one dataset reader (:func:`sk_tracking.data.dataset.read_dataset`,
    which checks every row and the header against the metadata's ``n_frames``). The
    Dataset's layout is the per-frame :data:`FRAME_LAYOUT`; its X rows are whole windows
    (``n_frames * 84`` values), which :class:`MotionFeatures` reads.

    Raises:
        MotionError: on a missing file or metadata, metadata that is not a motion
            dataset's, a width that disagrees with ``n_frames``, or any bad row.
    """
    from sk_tracking.data import dataset as recorded
    from sk_tracking.data import project
    from sk_tracking.data import metadata
    meta_path = metadata.metadata_path(csv_path)
    if not os.path.isfile(csv_path):
        raise MotionError('%s: no such file' % csv_path)
    if not os.path.isfile(meta_path):
        raise MotionError('%s: a motion dataset needs its metadata %s' % (csv_path, meta_path))
    try:
        meta = metadata.read_metadata(meta_path)
        if meta.get('kind') != 'motion':
            raise MotionError('%s: not a motion dataset (metadata kind %r; write one with '
                              '"python -m sk_tracking augment")' % (csv_path, meta.get('kind')))
        dataset = recorded.read_dataset(csv_path)
    except project.DatasetError as exc:
        raise MotionError(str(exc)) from None
    return dataset._replace(layout=FRAME_LAYOUT)
