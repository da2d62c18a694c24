"""The training job as the trainer node and ``python -m sk_tracking train`` run it: a dataset
file in; a bundle, a JSON report and a confusion-matrix PNG out, every path checked first."""

import collections
import io
import json
import os
from typing import Any, Iterable, Optional, Sequence, Tuple

from sk_tracking.data.dataset import read_dataset
from sk_tracking.learning.training import train
from sk_tracking.learning.training_rows import drop_classes, nobody_rows


def confusion_png_bytes(result: Any, name: Optional[str] = None) -> bytes:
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


def save_confusion_png(result: Any, path: str, name: Optional[str] = None) -> str:
    """Writes :func:`confusion_png_bytes` to ``path``, whole or not at all."""
    from sk_tracking.core.paths import atomic_write_bytes
    atomic_write_bytes(path, confusion_png_bytes(result, name))
    return path


TrainingRun = collections.namedtuple('TrainingRun', ['result', 'bundle_path', 'confusion_png', 'report_json',
                                                   'dropped_empty'])


def default_bundle_path(data_dir: str, csv_path: str) -> str:
    """``<data_dir>/models/<csv name>.skbundle``."""
    from sk_tracking.learning.bundle import EXTENSION
    from sk_tracking.learning.models_folder import models_dir
    return os.path.join(models_dir(data_dir), os.path.splitext(os.path.basename(csv_path))[0] + EXTENSION)


def replaceable_bundle(bundle_path: str, csv_path: str, replace: bool = False) -> bool:
    """True when a training run on ``csv_path`` may write ``bundle_path``.

    A new path, or a bundle trained on the same dataset (its ``source``: the model
    retrained), may be written; another model's bundle only with ``replace``.
    """
    from sk_tracking.learning.bundle_format import BundleError, read_meta
    if replace or not os.path.exists(bundle_path):
        return True
    try:
        source = read_meta(bundle_path).get('source') or ''
    except BundleError:
        return False  # unreadable: whose model it is cannot be told, so only --replace replaces it
    return bool(source) and os.path.realpath(source) == os.path.realpath(csv_path)


def output_paths(csv_path: str, data_dir: str, out: Optional[str] = None, report_json: Optional[str] = None,
                 confusion_png: Optional[str] = None, allow_outside: bool = False, replace: bool = False,
                 replace_hint: str = '--replace') -> Tuple[str, str, Optional[str]]:
    """The checked (bundle, confusion PNG or '', report JSON or None) paths of a training run.

    Every path goes through :func:`sk_tracking.core.paths.writable_path` and then
    :func:`sk_tracking.data.project.check_outputs` before anything is trained or written,
    so a bad report path leaves no bundle behind, and no output replaces the dataset,
    its metadata, another project's file or another model.

    Args:
        csv_path: the dataset CSV (names the default bundle; an input).
        data_dir: the data directory; relative paths are taken in it.
        out: bundle path; default :func:`default_bundle_path`; ``.skbundle`` is added
            when missing (see :func:`sk_tracking.learning.models_folder.output_path`).
        report_json: path of the report, or None.
        confusion_png: PNG path; None for beside the bundle (``NAME.confusion.png``), ''
            for none.
        allow_outside: accept paths outside ``data_dir`` (``--allow-outside``).
        replace: the bundle may replace another model's (``--replace``); without it only
            a bundle trained on the same dataset is replaced (:func:`replaceable_bundle`).
        replace_hint: how the user says ``replace``, for the message.

    Raises:
        sk_tracking.core.paths.PathError: naming the first path that cannot be written
            (:class:`sk_tracking.data.project.OutputConflictError` for one that would
            replace an input, a project's file or another model).
    """
    from sk_tracking.core.paths import writable_path
    from sk_tracking.data.project import check_outputs
    from sk_tracking.learning.bundle import EXTENSION
    from sk_tracking.learning.models_folder import output_path
    bundle_path = output_path(out or default_bundle_path(data_dir, csv_path), data_dir, allow_outside)
    if confusion_png is None:
        confusion_png = bundle_path[:-len(EXTENSION)] + '.confusion.png'
    if confusion_png:
        confusion_png = writable_path(confusion_png, data_dir, allow_outside, what='confusion matrix PNG')
    if report_json:
        report_json = writable_path(report_json, data_dir, allow_outside, what='report JSON')
    check_outputs([('bundle', bundle_path), ('confusion matrix PNG', confusion_png), ('report JSON', report_json)],
                  data_dir, inputs=[csv_path],
                  own=[bundle_path] if replaceable_bundle(bundle_path, csv_path, replace) else [],
                  replace_hint=replace_hint)
    return bundle_path, confusion_png, report_json


def write_outputs(files: Iterable[Tuple[str, bytes]]) -> None:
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


def train_to_bundle(csv_path: str, data_dir: str, out: Optional[str] = None, parts: Optional[Sequence[str]] = None,
                    report_json: Optional[str] = None, confusion_png: Optional[str] = None, allow_outside: bool = False,
                    drop: Sequence[str] = (), drop_empty: bool = False, replace: bool = False,
                    **train_kwargs: Any) -> 'TrainingRun':
    """Loads a CSV, trains, and writes the bundle, the confusion-matrix PNG and the report.

    The trainer command and the trainer node both call this. The output paths are
    checked first (:func:`output_paths`), the PNG and the report are made in memory
    after training, and the three files are written last: a failure at any step leaves
    none of them new.

    Args:
        csv_path: the dataset CSV.
        data_dir: the data directory (the bundle goes to ``<data_dir>/models`` by default).
        out, report_json, confusion_png, allow_outside, replace: see :func:`output_paths`.
        parts: parts of a bare CSV (see :func:`read_dataset`).
        drop: class names to leave out (see :func:`drop_classes`).
        drop_empty: leave out rows that hold nobody (see :func:`nobody_rows`); without
            it they are refused, naming their CSV lines.
        train_kwargs: passed to :func:`train`.

    Returns:
        a :class:`TrainingRun` (``dropped_empty``: how many rows ``drop_empty`` left out).

    Raises:
        DatasetError, TrainingError, sk_tracking.learning.bundle.BundleError,
        sk_tracking.core.paths.PathError.
    """
    from sk_tracking.learning.bundle import Bundle
    bundle_path, confusion_png, report_json = output_paths(csv_path, data_dir, out, report_json,
                                                           confusion_png, allow_outside, replace)
    dataset, dropped_empty = nobody_rows(read_dataset(csv_path, parts), drop=drop_empty)
    dataset = drop_classes(dataset, drop)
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
    return TrainingRun(result, bundle_path, confusion_png, report_json, dropped_empty)
