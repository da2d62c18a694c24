"""The training job as the trainer node and ``python -m sk_tracking train`` run it: a dataset
file in; a bundle, a JSON report and a confusion-matrix PNG out, every path checked first."""

import collections
import io
import json
import os

from sk_tracking.data.dataset import read_dataset
from sk_tracking.learning.algorithms import (DEFAULT_TEST_SIZE, DEFAULT_RANDOM_STATE, FEATURE_KINDS,
                                             DEFAULT_ALGORITHMS, TrainingError, parse_algorithms)
from sk_tracking.learning.algorithms import MAX_RANDOM_STATE  # seeds are 32-bit unsigned
from sk_tracking.learning.selection import POLICIES
from sk_tracking.learning.splits import SPLIT_MODES
from sk_tracking.learning.training import drop_classes, nobody_rows, train
from sk_tracking.perception.layout import LayoutError


def confusion_png_bytes(result, name=None):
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


def save_confusion_png(result, path, name=None):
    """Writes :func:`confusion_png_bytes` to ``path``, whole or not at all."""
    from sk_tracking.core.paths import atomic_write_bytes
    atomic_write_bytes(path, confusion_png_bytes(result, name))
    return path


TrainingRun = collections.namedtuple('TrainingRun', ['result', 'bundle_path', 'confusion_png', 'report_json',
                                                   'dropped_empty'])


def default_bundle_path(data_dir, csv_path):
    """``<data_dir>/models/<csv name>.skbundle``."""
    from sk_tracking.learning.bundle import EXTENSION, models_dir
    return os.path.join(models_dir(data_dir), os.path.splitext(os.path.basename(csv_path))[0] + EXTENSION)


def replaceable_bundle(bundle_path, csv_path, replace=False):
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


def output_paths(csv_path, data_dir, out=None, report_json=None, confusion_png=None, allow_outside=False,
                 replace=False, replace_hint='--replace'):
    """The checked (bundle, confusion PNG or '', report JSON or None) paths of a training run.

    Every path goes through :func:`sk_tracking.core.paths.writable_path` and then
    :func:`sk_tracking.data.project.check_outputs` before anything is trained or written,
    so a bad report path leaves no bundle behind, and no output replaces the dataset,
    its metadata, another project's file or another model.

    Args:
        csv_path: the dataset CSV (names the default bundle; an input).
        data_dir: the data directory; relative paths are taken in it.
        out: bundle path; default :func:`default_bundle_path`; ``.skbundle`` is added
            when missing (see :func:`sk_tracking.learning.bundle.output_path`).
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
    from sk_tracking.learning.bundle import EXTENSION, output_path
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


def write_outputs(files):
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


def train_to_bundle(csv_path, data_dir, out=None, parts=None, report_json=None, confusion_png=None,
                    allow_outside=False, drop=(), drop_empty=False, replace=False, **train_kwargs):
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


TrainerConfig = collections.namedtuple('TrainerConfig', [
    'csv', 'data_dir', 'out', 'parts', 'report_json', 'algorithms', 'features', 'test_size',
    'random_state', 'split', 'cv_folds', 'confusion_png', 'allow_outside_data_dir', 'drop_empty', 'replace',
    'selection'])


def trainer_config(lookup):
    """The trainer node's parameters, validated.

    Parameters: ``csv`` (required; relative paths are taken in ``data_dir``), ``data_dir``
    (default ``~/.ros/sk_tracking``), ``out`` ('' for ``<data_dir>/models/<csv name>``),
    ``parts`` ('' for the metadata's or the width's), ``report_json`` (''),
    ``confusion_png`` ('' for beside the bundle, ``none`` for no PNG),
    ``allow_outside_data_dir`` (false: ``out``, ``report_json`` and ``confusion_png``
    must resolve inside ``data_dir``), ``algorithms`` ('lr,rc,rf,gb'), ``features``
    ('normalised'), ``test_size`` (0.3), ``random_state`` (1234), ``split`` ('auto'),
    ``cv_folds`` (0), ``selection`` ('cheapest': the cheapest per frame of the models within
    one standard error of the best; 'best': the best score), ``drop_empty`` (false: rows in which nobody was found refuse the
    dataset, naming their lines; true: they are left out and counted, as ``train --drop-empty``),
    ``replace`` (false: ``out`` may replace only a bundle trained on the same dataset;
    true: any bundle, as ``train --replace``). No output may be the dataset, its
    metadata, another project's file or (``report_json``, ``confusion_png``) a bundle
    (:func:`sk_tracking.data.project.check_outputs`).

    Raises:
        sk_tracking.core.params.ParameterError: naming the first bad parameter.
    """
    from sk_tracking.data.project import DEFAULT_DATA_DIR, expand_data_dir
    from sk_tracking.perception.layout import parse_parts
    from sk_tracking.core.params import ParameterError, Params, parse_enable, parse_float
    from sk_tracking.core.paths import PathError, check_data_dir

    get = Params(lookup).raw

    data_dir = expand_data_dir(str(get('data_dir', DEFAULT_DATA_DIR)))
    try:
        check_data_dir(data_dir)
    except PathError as exc:
        raise ParameterError('parameter data_dir: %s' % exc) from None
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
        if isinstance(value, bool) or not isinstance(value, int) or value < 0 or \
                (name == 'random_state' and value > MAX_RANDOM_STATE):
            raise ParameterError('parameter %s must be a whole number >= 0%s, got %r' % (
                name, ' and <= %d' % MAX_RANDOM_STATE if name == 'random_state' else '', value))
    if cv_folds == 1:
        raise ParameterError('parameter cv_folds must be 0 (none) or >= 2, got 1')
    selection = get('selection', 'cheapest')
    if selection not in POLICIES:
        raise ParameterError('parameter selection must be one of %s, got %r' % (', '.join(POLICIES), selection))
    allow_outside = parse_enable(get('allow_outside_data_dir', False), 'allow_outside_data_dir')
    replace = parse_enable(get('replace', False), 'replace')
    out = str(get('out', '')).strip() or None
    report = str(get('report_json', '')).strip() or None
    png = str(get('confusion_png', '')).strip()
    png = '' if png.lower() == 'none' else (png or None)
    # Each output path is checked here, so a bad one is a bad parameter (exit 2) before
    # any training, never a failure after the bundle is saved.
    for name, given in (('out', {}), ('report_json', {'report_json': report}),
                        ('confusion_png', {'confusion_png': png})):
        try:
            output_paths(csv_path, data_dir, allow_outside=allow_outside, replace=replace,
                         replace_hint='replace:=true', **dict({'out': out, 'confusion_png': ''}, **given))
        except PathError as exc:
            raise ParameterError('parameter %s: %s' % (name, exc)) from None
    try:
        bundle_path, png_path, report_path = output_paths(csv_path, data_dir, out, report, png, allow_outside,
                                                          replace, replace_hint='replace:=true')
    except PathError as exc:
        raise ParameterError('parameters out, report_json, confusion_png: %s' % exc) from None
    return TrainerConfig(
        csv=csv_path, data_dir=data_dir, out=bundle_path, parts=parts, report_json=report_path,
        algorithms=algorithms, features=features,
        test_size=parse_float(get('test_size', DEFAULT_TEST_SIZE), 'test_size', 0.01, 0.99),
        random_state=random_state, split=split, cv_folds=cv_folds, confusion_png=png_path,
        allow_outside_data_dir=allow_outside, drop_empty=parse_enable(get('drop_empty', False), 'drop_empty'),
        replace=replace, selection=selection)
