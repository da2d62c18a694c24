"""The one reader of dataset CSVs and their metadata.

A project ``NAME`` (:mod:`sk_tracking.data.project`) is ``NAME.csv``, the header
``class,x1,y1,z1,v1,...,xN,yN,zN,vN`` (the original project's format,
:meth:`sk_tracking.perception.layout.Layout.csv_header`) and one row per labelled frame, and
``NAME.json`` (:mod:`sk_tracking.data.metadata`). :func:`scan` and :func:`read_dataset`
parse a CSV once, every row checked (its header by :mod:`sk_tracking.data.dataset_header`,
class names by :mod:`sk_tracking.data.class_names`); the writer, the trainer, ``dataset validate``,
motion training and augmentation all read through them.

This module is plain Python; it never imports rospy or mediapipe."""

import collections
import csv
import io
import math
import os
import warnings

import numpy as np

from sk_tracking.core import files
from sk_tracking.data.class_names import class_name_problem
from sk_tracking.data.dataset_header import check_header
from sk_tracking.data.metadata import metadata_path, read_metadata
from sk_tracking.data.project import DatasetError


#: Largest magnitude a landmark value may have. MediaPipe's normalised coordinates lie
#: near [0, 1] (a little outside for a landmark beyond the image edge), visibility in
#: [0, 1]; a value a thousand image widths away is a broken file, and values like 1e308
#: overflow the scaler into NaN, so they are refused like text.
MAX_ABS_VALUE = 1000.0

#: Largest dataset CSV read (it is read whole; 30 minutes of holistic rows at 30 fps is
#: about 1 GB, and needs several times that in memory once parsed).
MAX_DATASET_BYTES = 2 << 30

#: How :func:`validate` and the trainer name a torn last line.
PARTIAL_LINE = 'partial last line (the recording stopped in the middle of a row); readers drop it'

#: Rows converted to numbers in one numpy call (a bad one is then looked for in its block).
_BLOCK_ROWS = 2048

Problem = collections.namedtuple('Problem', ['line', 'message'])
Problem.__doc__ = """One finding of :func:`validate`: 1-based file line (0: the metadata file)."""

Dataset = collections.namedtuple('Dataset', ['X', 'y', 'layout', 'groups', 'metadata', 'path'])
Dataset.__doc__ = """The rows of one dataset CSV, as the trainer uses them.

Attributes:
    X: float64 array (n_rows, n_values): ``layout.n_values`` for a per-frame dataset,
        ``n_frames * layout.n_values`` for a motion dataset (metadata ``kind: motion``).
    y: array of class names (str), one per row.
    layout: the Layout of the value columns (of one frame, for a motion dataset).
    groups: array of source names per row (for grouped splits), or None.
    metadata: the metadata dict (empty for a bare CSV).
    path: the CSV path ('' when built in memory).
"""


def _read_bytes(csv_path):
    """The bytes of a dataset CSV.

    Raises:
        DatasetError: when the file cannot be opened or read (missing, a folder).
    """
    try:
        # A FIFO would block for good, a device (/dev/zero) be read forever: refused by name.
        return files.read_bytes(csv_path, MAX_DATASET_BYTES)
    except OSError as exc:
        raise DatasetError('%s: %s' % (csv_path, exc.strerror or exc)) from None


def _decode_problem(data, exc):
    """A :class:`Problem` naming the line of the first byte that is not UTF-8."""
    line = data.count(b'\n', 0, exc.start) + 1
    return Problem(line, 'byte 0x%02x is not UTF-8 text (the file must be UTF-8)' % data[exc.start])


def _torn_last_line(text, width):
    """(1-based line number, bytes) of a torn last line of ``text``, or None.

    A recorder killed in the middle of a write leaves a last line without its newline
    and with fewer fields than the header. A last line without newline that has every
    field (an older file, an editor) is not torn.
    """
    if not text or text.endswith('\n'):
        return None
    start = text.rfind('\n') + 1
    if start == 0:
        return None  # only a header line: nothing to drop
    last = text[start:]
    try:
        fields = next(csv.reader([last]), [])
    except csv.Error:
        fields = []
    if len(fields) == width:
        return None
    return text.count('\n') + 1, len(last.encode('utf-8'))


class Scan:
    """What one pass over a dataset CSV (and its metadata) found.

    Built by :func:`scan`; :func:`read_dataset`, :func:`validate`, :func:`info` and
    :class:`DatasetWriter` all read files through it, so every reader treats a
    byte-order mark, a torn last line, bad rows and bad metadata the same way.

    Attributes:
        path: the CSV path.
        metadata: the metadata dict, or None (no file, or unreadable: see ``problems``).
        header: the header row (list of names; [] when unreadable).
        layout: the Layout of the values, or None when the header fits none.
        n_rows: data rows (non-empty lines after the header, bad ones included, a torn
            last line not).
        classes: Counter of the classes of those rows.
        labels: class per data row, in file order.
        X: float64 array of the values of every row when ``values`` was asked for and no
            row has a problem, else None.
        problems: list of :class:`Problem` (line 0: the metadata; line 1: the header).
        torn: (line, bytes) of a torn last line (not counted as a row), or None.
        header_error: why the header cannot be used, or None.
    """

    def __init__(self, path):
        self.path = path
        self.metadata = None
        self.header = []
        self.layout = None
        self.n_rows = 0
        self.classes = collections.Counter()
        self.labels = []
        self.X = None
        self.problems = []
        self.torn = None
        self.header_error = None

    @property
    def row_problems(self):
        """Problems of the CSV lines (the header included), not of the metadata."""
        return [p for p in self.problems if p.line > 0]


def scan(csv_path, parts=None, values=True):
    """Reads a dataset CSV and its metadata once and checks both.

    Args:
        csv_path: the CSV file.
        parts: the parts of a bare CSV whose width fits several layouts.
        values: parse and check every value (``False``: classes and widths only, for
            the writer and ``info``, which do not need the numbers).

    Returns:
        a :class:`Scan`.

    Raises:
        DatasetError: when the CSV cannot be opened (missing, a folder, unreadable).
    """
    result = Scan(csv_path)
    try:
        result.metadata = read_metadata(metadata_path(csv_path))
    except DatasetError as exc:
        result.problems.append(Problem(0, str(exc)))
    data = _read_bytes(csv_path)
    try:
        text = data.decode('utf-8-sig')  # a byte-order mark (spreadsheet export) is not data
    except UnicodeDecodeError as exc:
        result.problems.append(_decode_problem(data, exc))
        result.header_error = 'line %d: %s' % result.problems[-1]
        return result
    reader = csv.reader(io.StringIO(text))
    try:
        result.header = next(reader, [])
        result.layout = check_header(result.header, result.metadata, parts)
    except (DatasetError, csv.Error) as exc:
        result.header_error = str(exc)
        result.problems.append(Problem(1, str(exc)))
        if not result.header or result.header[0] != 'class':
            return result  # not a dataset: its rows mean nothing
    width = len(result.header)
    result.torn = _torn_last_line(text, width)
    torn_line = result.torn[0] if result.torn else None
    block, block_lines = [], []
    blocks = []
    try:
        for row in reader:
            line = reader.line_num
            if line == torn_line:
                continue
            if not row:
                result.problems.append(Problem(line, 'empty line'))
                continue
            result.n_rows += 1
            result.classes[row[0]] += 1
            result.labels.append(row[0])
            if len(row) != width:
                result.problems.append(Problem(line, 'row has %d values, the header has %d (%s)' % (
                    len(row) - 1, width - 1, 'truncated' if len(row) < width else 'too long')))
                continue
            problem = class_name_problem(row[0])
            if problem:
                result.problems.append(Problem(line, problem))
            if values:
                block.append(row)
                block_lines.append(line)
                if len(block) >= _BLOCK_ROWS:
                    blocks.append(_block_values(block, block_lines, result.header, result.problems))
                    block, block_lines = [], []
    except csv.Error as exc:
        result.problems.append(Problem(reader.line_num, 'not readable as CSV: %s' % exc))
    if values and block:
        blocks.append(_block_values(block, block_lines, result.header, result.problems))
    if values and not result.row_problems:
        result.X = (np.vstack(blocks) if blocks else np.zeros((0, width - 1)))
    result.problems.sort(key=lambda p: p.line)
    return result


#: Dataset kinds the metadata's ``kind`` may name (absent: one frame per row).
DATASET_KINDS = ('motion',)


def metadata_problems(found):
    """What the metadata of a scanned dataset gets wrong about its CSV, as line-0 problems.

    The one check of metadata against the rows: ``dataset validate`` lists these and
    :func:`read_dataset` (``train``, ``augment``, ``train-motion``, ``predict``) refuses a
    dataset that has any, so a file ``validate`` rejects is never trained on. Checked:
    ``kind`` (absent or one of :data:`DATASET_KINDS`); ``n_values`` (the header's value
    columns); ``required_parts`` (a list of the dataset's own parts); ``classes`` (the
    rows' counts); ``sources`` when listed (one after the other from row 0, no gap and no
    overlap, covering every row, each one's ``classes`` those of its rows).

    Args:
        found: a :class:`Scan` whose header could be read.

    Returns:
        list of :class:`Problem` (line 0), empty when the metadata tells the truth or is absent.
    """
    meta = found.metadata
    if meta is None or found.header_error is not None:
        return []
    out = []

    def problem(text):
        out.append(Problem(0, 'metadata ' + text))

    kind = meta.get('kind')
    if kind is not None and kind not in DATASET_KINDS:
        problem('kind %r is not one of %s (absent: one frame per row)' % (kind, ', '.join(DATASET_KINDS)))
    n_values = meta.get('n_values')
    if n_values is not None and n_values != len(found.header) - 1:
        problem('n_values %r, but the header has %d value columns' % (n_values, len(found.header) - 1))
    required = meta.get('required_parts')
    if required is not None:
        parts = list(found.layout.parts) if found.layout is not None else []
        if not isinstance(required, list) or not all(isinstance(p, str) and p in parts for p in required):
            problem('required_parts %r must be a list of the dataset\'s parts (%s)' % (required, ','.join(parts)))
    if meta.get('classes') is not None and dict(found.classes) != meta.get('classes'):
        problem('classes %s differ from the rows %s' % (meta.get('classes'), dict(sorted(found.classes.items()))))
    end = 0
    sources = meta.get('sources', [])
    for source in sources if isinstance(sources, list) else [{'name': repr(sources)}]:
        source = source if isinstance(source, dict) else {'name': repr(source)}
        first, count = source.get('first_row'), source.get('n_rows', 0)
        if first != end:
            problem('source %r starts at row %r, expected %d (sources follow one another: no gap, no overlap)'
                    % (source.get('name'), first, end))
        if isinstance(first, int) and isinstance(count, int):
            claimed = source.get('classes')
            if claimed is not None and claimed != dict(collections.Counter(found.labels[first:first + count])):
                problem('source %r claims classes %s, its rows hold %s' % (
                    source.get('name'), claimed,
                    dict(sorted(collections.Counter(found.labels[first:first + count]).items()))))
            end = first + count
    if sources and end != found.n_rows:  # no sources listed claims nothing about them
        problem('sources cover %d rows, the file has %d' % (end, found.n_rows))
    return out


def _block_values(rows, lines, header, problems):
    """The values of ``rows`` as an array; bad cells are added to ``problems`` by line and column."""
    try:
        block = np.array([row[1:] for row in rows], dtype=np.float64)
    except ValueError:
        block = None
    if block is not None:
        bad = ~np.isfinite(block) | (np.abs(block) > MAX_ABS_VALUE)
        if not bad.any():
            return block
        check = np.flatnonzero(bad.any(axis=1))
    else:
        check = range(len(rows))
    for i in check:
        for column, value in zip(header[1:], rows[i][1:]):
            try:
                number = float(value)
            except ValueError:
                number = float('nan')
            if not math.isfinite(number):
                problems.append(Problem(lines[i], 'column %s is %r, not a finite number' % (column, value)))
                break
            if abs(number) > MAX_ABS_VALUE:
                problems.append(Problem(lines[i], 'column %s is %r, out of range (landmark values lie '
                                                  'within +-%g)' % (column, value, MAX_ABS_VALUE)))
                break
    return np.zeros((len(rows), len(header) - 1))


def groups_from_sources(sources, n_rows, csv_path=''):
    """Per-row source names from the metadata's ``sources``, or None without sources.

    Args:
        sources: the metadata's list of ``{name, first_row, n_rows}``.
        n_rows: data rows in the CSV.
        csv_path: for messages.

    Raises:
        DatasetError: for a source without those keys or one reaching past the rows.
    """
    if not sources:
        return None
    if not isinstance(sources, list):
        raise DatasetError('%s: metadata sources must be a list, got %r' % (csv_path, sources))
    groups = np.array(['<unlisted>'] * n_rows, dtype=object)
    for source in sources:
        try:
            first, count, name = int(source['first_row']), int(source['n_rows']), str(source['name'])
        except (KeyError, TypeError, ValueError):
            raise DatasetError('%s: metadata source %r needs name, first_row and n_rows'
                               % (csv_path, source)) from None
        if first < 0 or count < 0 or first + count > n_rows:
            raise DatasetError('%s: source %s covers rows %d..%d but the CSV has %d rows'
                               % (csv_path, name, first, first + count - 1, n_rows))
        groups[first:first + count] = name
    return groups


class DatasetWarning(UserWarning):
    """A dataset CSV was read with a repair (a torn last line dropped)."""


def read_dataset(csv_path, parts=None):
    """Reads a dataset CSV and its metadata, checked, for training.

    The one reader the trainer, ``predict``, ``augment`` and the motion trainer use:
    the file is parsed once, every row checked before any is used (garbage is refused
    by line, never trained on), a torn last line dropped with a :class:`DatasetWarning`.

    Args:
        csv_path: a CSV with header ``class,x1,y1,z1,v1,...``.
        parts: the parts of the value columns; needed for a bare CSV whose width fits
            several layouts (84 values is either hand). With metadata, it must agree.

    Returns:
        a :class:`Dataset`.

    Raises:
        DatasetError: on a missing file, unreadable metadata, a bad header, bad rows
            (width, class, values that are not numbers or out of range), or metadata
            that disagrees with the rows (:func:`metadata_problems`: what ``dataset
            validate`` rejects). The message names the file and the lines.
    """
    if not os.path.exists(csv_path):
        raise DatasetError('%s: no such file' % csv_path)
    if files.is_regular(csv_path) and os.path.getsize(csv_path) == 0:
        raise DatasetError('%s: the file is empty (no header, no rows)' % csv_path)
    found = scan(csv_path, parts)
    meta_problems = [p for p in found.problems if p.line == 0]
    if meta_problems and found.metadata is None:
        raise DatasetError(meta_problems[0].message)
    if found.header_error:
        raise DatasetError('%s: %s' % (csv_path, found.header_error))
    problems = found.row_problems
    if problems:
        shown = '; '.join('line %d: %s' % p for p in problems[:5])
        more = ' (and %d more)' % (len(problems) - 5) if len(problems) > 5 else ''
        raise DatasetError('%s: %d bad rows, refusing to train on them: %s%s (check with "dataset validate")'
                           % (csv_path, len(problems), shown, more))
    lies = metadata_problems(found)
    if lies:  # the same findings as "dataset validate": what it rejects is never trained on
        raise DatasetError('%s: %s%s (check with "dataset validate")' % (
            metadata_path(csv_path), lies[0].message,
            ' (and %d more metadata problems)' % (len(lies) - 1) if len(lies) > 1 else ''))
    if found.torn is not None:
        warnings.warn('%s: line %d: %s' % (csv_path, found.torn[0], PARTIAL_LINE), DatasetWarning, stacklevel=2)
    metadata = found.metadata or {}
    groups = groups_from_sources(metadata.get('sources') or [], found.n_rows, csv_path)
    return Dataset(found.X, np.array(found.labels, dtype=str) if found.labels else np.array([], dtype=str),
                   found.layout, groups, metadata, csv_path)
