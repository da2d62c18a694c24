"""Labelled landmark datasets on disk: the CSV file, its metadata, checks and summaries.

A project ``NAME`` in a data directory is two files:

- ``NAME.csv``: the header ``class,x1,y1,z1,v1,...,xN,yN,zN,vN`` (the original
  project's format, :meth:`sk_tracking.layout.Layout.csv_header`) and one row per
  labelled frame;
- ``NAME.json``: the metadata (format 1): parts, per-class row counts, the sources the
  rows came from (``first_row`` is the 0-based index of a source's first data row, the
  header not counted, and ``n_rows`` its row count, so the rows of one take can be
  grouped), the MediaPipe version and the created/updated times (UTC, ISO 8601).

:class:`DatasetWriter` appends to a project: the file stays open and buffered, is
flushed at least every ``flush_period_s`` and on :meth:`DatasetWriter.close`, and is
never mixed: an existing file whose header differs is refused, untouched.
:func:`info` and :func:`validate` read a CSV back.

This module is plain Python; it never imports rospy or mediapipe.
"""

import collections
import csv
import datetime
import io
import json
import math
import os
import time

from sk_tracking.layout import Layout, LayoutError

#: The metadata format this module writes.
FORMAT_VERSION = 1

#: Where user data goes when nothing else is said (expanded at run time).
DEFAULT_DATA_DIR = '~/.ros/sk_tracking'

#: Skip reason for a frame without a class label.
SKIP_UNLABELLED = 'unlabelled'

#: Skip reason for a frame whose layout is not the file's.
SKIP_OTHER_LAYOUT = 'other layout'


class DatasetError(ValueError):
    """A dataset file cannot be used as asked. The message names the file."""


class HeaderMismatchError(DatasetError):
    """An existing project file has another layout than the rows to append."""


class WriteFailedError(DatasetError):
    """Rows could not be written (disk full, I/O error). The file keeps only whole rows."""


def expand_data_dir(data_dir):
    """``data_dir`` with ``~`` and environment variables expanded (at run time, not import)."""
    return os.path.abspath(os.path.expandvars(os.path.expanduser(str(data_dir or DEFAULT_DATA_DIR))))


def check_project_name(project):
    """Returns ``project`` if it can name a file in the data directory.

    Raises:
        DatasetError: for an empty name, a path separator or a leading dot.
    """
    name = str(project).strip()
    if not name or '/' in name or '\\' in name or name.startswith('.'):
        raise DatasetError('project name %r must be a plain file name (no "/", no leading ".")' % (project,))
    return name


def project_paths(data_dir, project):
    """The (csv_path, json_path) of ``project`` in ``data_dir`` (expanded)."""
    base = os.path.join(expand_data_dir(data_dir), check_project_name(project))
    return base + '.csv', base + '.json'


def metadata_path(csv_path):
    """The metadata file beside a CSV file: same name, ``.json``."""
    root, _ = os.path.splitext(csv_path)
    return root + '.json'


def mediapipe_version():
    """The installed MediaPipe version (read from package metadata, without importing it)."""
    try:
        from importlib import metadata
        return metadata.version('mediapipe')
    except Exception:  # not installed, or metadata unreadable: recorded as unknown
        return 'unknown'


def utc_now_iso():
    """The current UTC time as ``YYYY-MM-DDTHH:MM:SSZ``."""
    return datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ')


def header_layout(header, parts=None):
    """The layout a CSV header row describes, or None when the header is not a dataset's.

    Args:
        header: the first row, split into fields.
        parts: the parts from the metadata, when known (84 values fit either hand).
    """
    if not header or header[0] != 'class':
        return None
    try:
        layout = Layout.from_width(len(header) - 1, parts)
    except LayoutError:
        return None
    return layout if header == layout.csv_header() else None


def describe_header(header, parts=None):
    """A human-readable description of a header row, for refusal messages."""
    layout = header_layout(header, parts)
    if layout is not None:
        return layout.describe()
    if not header:
        return 'an empty header'
    return 'a header of %d columns starting %s' % (len(header), ','.join(header[:3]))


def _read_header(csv_path):
    with open(csv_path, newline='') as f:
        return next(csv.reader(f), [])


def _scan_rows(csv_path):
    """The classes of every data row, in order (fast: only the first field is parsed)."""
    classes = []
    with open(csv_path, newline='') as f:
        reader = csv.reader(f)
        next(reader, None)
        for row in reader:
            if row:
                classes.append(row[0])
    return classes


def _ends_with_newline(path):
    with open(path, 'rb') as f:
        f.seek(0, os.SEEK_END)
        if f.tell() == 0:
            return True
        f.seek(-1, os.SEEK_END)
        return f.read(1) == b'\n'


def partial_last_line(csv_path, width=None):
    """The torn last line of a CSV, as (1-based line number, byte offset where it starts), or None.

    A recorder killed in the middle of a write can leave a last line without its newline
    and with fewer fields than the header. A last line without newline that has every
    field (an older file, an editor) is not torn.

    Args:
        csv_path: the CSV file.
        width: fields per row; the header's when None.
    """
    if _ends_with_newline(csv_path):
        return None
    with open(csv_path, 'rb') as f:
        data = f.read()
    start = data.rfind(b'\n') + 1
    if start == 0:
        return None  # only a header line: nothing to drop
    if width is None:
        width = len(next(csv.reader(io.StringIO(data[:start].decode('utf-8', 'replace'))), []))
    fields = next(csv.reader([data[start:].decode('utf-8', 'replace')]), [])
    if len(fields) == width:
        return None
    return data.count(b'\n') + 1, start


def read_metadata(json_path):
    """The metadata dict of ``json_path``, or None if the file does not exist.

    Raises:
        DatasetError: when the file is not valid JSON or not format 1.
    """
    if not os.path.exists(json_path):
        return None
    try:
        with open(json_path) as f:
            meta = json.load(f)
    except (OSError, ValueError) as exc:
        raise DatasetError('%s: unreadable metadata: %s' % (json_path, exc)) from None
    if not isinstance(meta, dict) or meta.get('format') != FORMAT_VERSION:
        raise DatasetError('%s: metadata format %r, expected %d'
                           % (json_path, meta.get('format') if isinstance(meta, dict) else None,
                              FORMAT_VERSION))
    return meta


def write_metadata(json_path, meta):
    """Writes ``meta`` atomically (temporary file, then rename), so a reader never sees half.

    Raises:
        OSError: when the file cannot be written (the temporary file is removed).
    """
    tmp = json_path + '.tmp'
    try:
        with open(tmp, 'w') as f:
            json.dump(meta, f, indent=1)
            f.write('\n')
        os.replace(tmp, json_path)
    except OSError:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


class DatasetWriter:
    """Appends labelled rows of one layout to a project's CSV and keeps its metadata.

    Opening checks an existing CSV: its header must be exactly this layout's, otherwise
    :class:`HeaderMismatchError` names both layouts and the file is left as it was. Rows
    are buffered in memory; :meth:`write` flushes when ``flush_period_s`` has passed since
    the last flush, :meth:`flush` and :meth:`close` always do. A flush writes whole rows in
    one go, then the metadata, then syncs, so a process killed at any moment leaves the
    CSV and its metadata in step (at most one torn last line, which readers drop). When a
    flush fails (disk full), the CSV is cut back to its last whole flushed row, the
    metadata rewritten for those rows, and :class:`WriteFailedError` raised; the writer
    then refuses further rows. A torn last line found on opening is cut off
    (``repaired`` says so). Not thread-safe: a caller with several threads holds one lock
    around it.

    Args:
        csv_path: the project CSV (created with its header when absent; the folder too).
        layout: the :class:`~sk_tracking.layout.Layout` of every row.
        source_name: what the rows of this session come from (a video, a topic, a bag);
            recorded as one entry of the metadata's ``sources``.
        required_parts: parts that must be present in a frame for it to be written;
            frames missing one are skipped and counted under ``missing PART``.
        flush_period_s: longest time rows stay in the buffer (> 0).
        clock: monotonic time source in seconds (injectable for tests).

    Raises:
        HeaderMismatchError: the existing CSV has another header.
        WriteFailedError: the header could not be written (disk full).
        DatasetError: unreadable metadata, metadata of other parts, a CSV shorter than its
            metadata says, or a required part not in ``layout``.
    """

    def __init__(self, csv_path, layout, source_name, required_parts=(), flush_period_s=1.0,
                 clock=time.monotonic):
        if not flush_period_s > 0:
            raise DatasetError('flush_period_s must be > 0, got %r' % (flush_period_s,))
        self.csv_path = os.path.abspath(csv_path)
        self.json_path = metadata_path(self.csv_path)
        self.layout = layout
        self.source_name = str(source_name)
        self.required_parts = tuple(required_parts)
        for part in self.required_parts:
            layout.slice_of(part)  # raises LayoutError for a part outside the layout
        self._required_index = [layout.parts.index(p) for p in self.required_parts]
        self.flush_period_s = float(flush_period_s)
        self._clock = clock
        self.header = layout.csv_header()
        self.rows_written = 0
        self.classes = collections.Counter()
        self.skipped = collections.Counter()
        self.closed = False
        self.failed = None  # the WriteFailedError once a flush failed
        self.lost_rows = 0
        self.repaired = None  # what was cut from a torn file on opening

        meta = read_metadata(self.json_path)
        exists = os.path.exists(self.csv_path) and os.path.getsize(self.csv_path) > 0
        if exists:
            torn = partial_last_line(self.csv_path, len(self.header))
            if torn is not None:
                line, offset = torn
                with open(self.csv_path, 'r+b') as f:
                    f.truncate(offset)
                self.repaired = ('cut the partial last line %d of %s (a recording stopped in the middle '
                                 'of a row)' % (line, self.csv_path))
            existing = _read_header(self.csv_path)
            if existing != self.header:
                raise HeaderMismatchError(
                    '%s has layout %s; the rows to append have layout %s: refusing to mix '
                    'layouts in one file (choose another project or the same parts)'
                    % (self.csv_path, describe_header(existing, meta and meta.get('parts')),
                       layout.describe()))
        if meta is not None and tuple(meta.get('parts', ())) != layout.parts:
            raise DatasetError('%s records parts %s, the rows have parts %s'
                               % (self.json_path, ','.join(meta.get('parts', ())), ','.join(layout.parts)))
        self._meta = self._reconcile(meta, exists)
        self.first_row = sum(self._meta['classes'].values())

        os.makedirs(os.path.dirname(self.csv_path), exist_ok=True)
        needs_newline = exists and not _ends_with_newline(self.csv_path)
        # Unbuffered file, rows buffered here: a flush then writes whole rows or, when it
        # fails, can be undone exactly (a library buffer would keep half a row to retry).
        self._file = open(self.csv_path, 'ab', buffering=0)
        self._committed_size = os.fstat(self._file.fileno()).st_size
        self._committed_classes = collections.Counter()
        self._buffer = io.StringIO()
        self._csv = csv.writer(self._buffer, lineterminator='\n')
        if needs_newline:  # a complete last row without its newline must not swallow the next one
            self._buffer.write('\n')
        if not exists:
            self._csv.writerow(self.header)
        self._last_flush = self._clock()
        try:
            self.flush()
        except WriteFailedError:
            self._file.close()
            self.closed = True
            raise

    def _reconcile(self, meta, exists):
        """Metadata that accounts for every row already in the CSV."""
        now = utc_now_iso()
        if meta is None:
            meta = {'format': FORMAT_VERSION, 'project': os.path.splitext(os.path.basename(self.csv_path))[0],
                    'parts': list(self.layout.parts), 'n_values': self.layout.n_values,
                    'classes': {}, 'sources': [], 'mediapipe_version': mediapipe_version(),
                    'created': now, 'updated': now}
        if not exists:
            meta['classes'], meta['sources'] = {}, []
            return meta
        rows = _scan_rows(self.csv_path)
        covered = sum(s.get('n_rows', 0) for s in meta['sources'])
        if len(rows) < covered:
            raise DatasetError('%s has %d rows but its metadata accounts for %d: the CSV was cut or '
                               'edited; check it with "dataset validate"' % (self.csv_path, len(rows), covered))
        if len(rows) > covered:
            # Rows without a source entry: a file from the original project, or a session
            # stopped between a CSV flush and the metadata write. Account for them as one.
            extra = collections.Counter(rows[covered:])
            meta['sources'].append({'name': 'unrecorded source (rows found in %s)' % os.path.basename(self.csv_path),
                                    'first_row': covered, 'n_rows': len(rows) - covered,
                                    'classes': dict(sorted(extra.items()))})
        meta['classes'] = dict(sorted(collections.Counter(rows).items()))
        return meta

    def write(self, label, h_key, present=None, layout=None):
        """Appends one frame, unless it is skipped.

        Args:
            label: the class; an empty label skips the frame (``unlabelled``).
            h_key: the ``layout.n_values`` numbers of the frame.
            present: per-part presence flags (needed when parts are required).
            layout: the frame's layout when it may differ from the file's; a different
                one skips the frame (``other layout``) instead of mixing layouts.

        Returns:
            True when the row was written (to the buffer), False when skipped.

        Raises:
            DatasetError: after :meth:`close`.
            LayoutError: when ``h_key`` has the wrong length.
        """
        if self.closed:
            raise DatasetError('%s: write after close' % self.csv_path)
        if self.failed is not None:
            raise self.failed
        if not label:
            self.skipped[SKIP_UNLABELLED] += 1
            return False
        if layout is not None and layout != self.layout:
            self.skipped[SKIP_OTHER_LAYOUT] += 1
            return False
        if self._required_index:
            if present is None:
                raise LayoutError('presence flags are needed to check required parts %s'
                                  % ','.join(self.required_parts))
            for index in self._required_index:
                if not present[index]:
                    self.skipped['missing ' + self.layout.parts[index]] += 1
                    return False
        if len(h_key) != self.layout.n_values:
            raise LayoutError('H_Key has %d values, layout %s needs %d'
                              % (len(h_key), ','.join(self.layout.parts), self.layout.n_values))
        row = [label]
        row.extend(h_key)
        self._csv.writerow(row)
        self.rows_written += 1
        self.classes[label] += 1
        if self._clock() - self._last_flush >= self.flush_period_s:
            self.flush()
        return True

    def flush_if_due(self):
        """Flushes when ``flush_period_s`` has passed since the last flush (for timers)."""
        if not self.closed and self.failed is None and self._clock() - self._last_flush >= self.flush_period_s:
            self.flush()

    def flush(self):
        """Writes buffered rows to the file, rewrites the metadata, then syncs both.

        Raises:
            WriteFailedError: the rows could not be written; the file is cut back to the
                rows of the previous flush and every later call raises it again.
        """
        if self.closed:
            return
        if self.failed is not None:
            raise self.failed
        data = self._buffer.getvalue().encode('utf-8')
        fd = self._file.fileno()
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view):]
            write_metadata(self.json_path, self.metadata())
            os.fsync(fd)
        except OSError as exc:
            self._undo_flush(exc)
        self._committed_size += len(data)
        self._committed_classes = collections.Counter(self.classes)
        self._buffer.seek(0)
        self._buffer.truncate()
        self._last_flush = self._clock()

    def _undo_flush(self, exc):
        """Cuts the CSV back to its last flushed row, records the loss and raises."""
        lost = self.rows_written - sum(self._committed_classes.values())
        self.lost_rows += lost
        self.rows_written -= lost
        self.classes = collections.Counter(self._committed_classes)
        try:
            os.ftruncate(self._file.fileno(), self._committed_size)
            write_metadata(self.json_path, self.metadata())
        except OSError:
            pass  # the metadata then lags the CSV; the next writer accounts for the rows
        self.failed = WriteFailedError(
            '%s: cannot write rows (%s); the file keeps the %d rows written before, the last %d '
            'rows are lost and recording stops' % (self.csv_path, exc.strerror or exc, self.rows_written, lost))
        raise self.failed

    def metadata(self):
        """The metadata dict as it stands, this session's rows included."""
        meta = dict(self._meta)
        classes = collections.Counter(meta['classes'])
        classes.update(self.classes)
        meta['classes'] = dict(sorted(classes.items()))
        meta['sources'] = list(meta['sources'])
        if self.rows_written:
            meta['sources'].append({'name': self.source_name, 'first_row': self.first_row,
                                    'n_rows': self.rows_written,
                                    'classes': dict(sorted(self.classes.items()))})
        meta['updated'] = utc_now_iso()
        return meta

    def summary(self):
        """This session's counts: rows written per class and frames skipped per reason."""
        return {'csv': self.csv_path, 'source': self.source_name, 'rows_written': self.rows_written,
                'first_row': self.first_row, 'classes': dict(sorted(self.classes.items())),
                'skipped': dict(sorted(self.skipped.items()))}

    def close(self):
        """Flushes and closes the file. Safe to call twice.

        Raises:
            WriteFailedError: the last rows could not be written (the file is closed).
        """
        if self.closed:
            return
        try:
            if self.failed is None:
                self.flush()
        finally:
            self._file.close()
            self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


#: How :func:`validate` and the trainer name a torn last line.
PARTIAL_LINE = 'partial last line (the recording stopped in the middle of a row); readers drop it'


def _row_problems(reader, header, torn_line=None):
    """Yields (line, row or None, problem message or None) for each data line of ``reader``.

    ``row`` is None for lines that are not counted as rows (empty, torn).
    """
    width = len(header)
    for row in reader:
        line = reader.line_num
        if line == torn_line:
            yield line, None, PARTIAL_LINE
            continue
        if not row:
            yield line, None, 'empty line'
            continue
        if len(row) != width:
            yield line, row, ('row has %d values, the header has %d (%s)'
                              % (len(row) - 1, width - 1, 'truncated' if len(row) < width else 'too long'))
            continue
        message = None if row[0] else 'empty class'
        for column, value in zip(header[1:], row[1:]):
            try:
                ok = math.isfinite(float(value))
            except ValueError:
                ok = False
            if not ok:
                message = 'column %s is %r, not a finite number' % (column, value)
                break
        yield line, row, message


def row_problems(csv_path):
    """Every bad data line of a CSV whose header is already checked, and its torn last line.

    Returns:
        (problems, torn_line): a list of :class:`Problem` for lines that are not whole rows
        of finite numbers with a class (the torn last line excluded), and the 1-based line
        number of a torn last line (see :func:`partial_last_line`) or None.
    """
    torn = partial_last_line(csv_path)
    torn_line = torn[0] if torn else None
    problems = []
    with open(csv_path, newline='') as f:
        reader = csv.reader(f)
        header = next(reader, [])
        for line, _, message in _row_problems(reader, header, torn_line):
            if message and line != torn_line:
                problems.append(Problem(line, message))
    return problems, torn_line


Problem = collections.namedtuple('Problem', ['line', 'message'])
Problem.__doc__ = """One finding of :func:`validate`: 1-based file line (0: the metadata file)."""


def _header_problem(header, parts):
    if not header:
        return 'the file is empty (no header)'
    if header[0] != 'class':
        return 'the header starts with %r, not "class"' % header[0]
    try:
        layout = Layout.from_width(len(header) - 1, parts)
    except LayoutError as exc:
        return 'header: %s' % exc
    if header != layout.csv_header():
        for i, (got, want) in enumerate(zip(header, layout.csv_header())):
            if got != want:
                return 'header column %d is %r, expected %r' % (i + 1, got, want)
    return None


def validate(csv_path, max_problems=100):
    """Checks a dataset CSV row by row, and its metadata when present.

    Findings: a bad header; rows of the wrong width; empty classes; values that are not
    finite numbers (the first per row, with its column name); metadata that disagrees
    with the file. The header is line 1.

    Args:
        csv_path: the CSV file.
        max_problems: stop collecting after this many (the rest are counted).

    Returns:
        (problems, n_rows): a list of :class:`Problem` (empty: valid) and the number of
        data rows read.

    Raises:
        DatasetError: if the file cannot be opened.
    """
    problems = []
    extra = 0

    def report(line, message):
        nonlocal extra
        if len(problems) < max_problems:
            problems.append(Problem(line, message))
        else:
            extra += 1

    try:
        meta = read_metadata(metadata_path(csv_path))
    except DatasetError as exc:
        meta = None
        report(0, str(exc))
    parts = meta.get('parts') if meta else None
    classes = collections.Counter()
    n_rows = 0
    try:
        f = open(csv_path, newline='')
    except OSError as exc:
        raise DatasetError('%s: %s' % (csv_path, exc.strerror)) from None
    with f:
        reader = csv.reader(f)
        header = next(reader, [])
        problem = _header_problem(header, parts)
        if problem:
            report(1, problem)
            return problems, 0
        torn = partial_last_line(csv_path, len(header))
        for line, row, message in _row_problems(reader, header, torn[0] if torn else None):
            if row:
                n_rows += 1
                classes[row[0]] += 1
            if message:
                report(line, message)
    if meta is not None:
        if dict(classes) != meta.get('classes'):
            report(0, 'metadata classes %s differ from the rows %s' % (meta.get('classes'), dict(sorted(classes.items()))))
        end = 0
        for source in meta.get('sources', []):
            if source.get('first_row') != end:
                report(0, 'metadata source %r starts at row %r, expected %d'
                       % (source.get('name'), source.get('first_row'), end))
            end = source.get('first_row', end) + source.get('n_rows', 0)
        if end != n_rows:
            report(0, 'metadata sources cover %d rows, the file has %d' % (end, n_rows))
    if extra:
        problems.append(Problem(0, '%d more problems not listed' % extra))
    return problems, n_rows


def info(csv_path):
    """A summary of a dataset CSV: layout, row count, per-class counts, sources.

    Returns:
        dict with ``csv``, ``parts`` (None when the header fits no single layout),
        ``n_values``, ``n_rows``, ``classes`` (counted from the rows) and, from the
        metadata when present, ``sources``, ``mediapipe_version``, ``created``, ``updated``.

    Raises:
        DatasetError: if the file cannot be read or is not a dataset CSV.
    """
    try:
        header = _read_header(csv_path)
    except OSError as exc:
        raise DatasetError('%s: %s' % (csv_path, exc.strerror)) from None
    if not header or header[0] != 'class':
        raise DatasetError('%s is not a dataset CSV: its header does not start with "class"' % csv_path)
    meta = read_metadata(metadata_path(csv_path))
    layout = header_layout(header, meta.get('parts') if meta else None)
    rows = _scan_rows(csv_path)
    out = {'csv': os.path.abspath(csv_path),
           'parts': list(layout.parts) if layout else None,
           'n_values': len(header) - 1,
           'n_rows': len(rows),
           'classes': dict(sorted(collections.Counter(rows).items()))}
    if meta is not None:
        for key in ('sources', 'mediapipe_version', 'created', 'updated'):
            out[key] = meta.get(key)
    return out



LoggerConfig = collections.namedtuple('LoggerConfig', [
    'data_dir', 'project', 'required_parts', 'flush_period_s', 'source_name'])


def logger_config(lookup):
    """The CSV logger node's configuration from its parameters.

    Parameters: ``data_dir`` (default :data:`DEFAULT_DATA_DIR`, expanded here, at run
    time), ``project`` (default ``demo``), ``required_parts`` (comma list, default none),
    ``flush_period_s`` (default 1.0), ``source_name`` (default: the topic, as the node
    passes it).

    Args:
        lookup: callable name -> value or :data:`sk_tracking.params.MISSING`.

    Raises:
        ParameterError: naming the first bad parameter.
    """
    from sk_tracking.layout import parse_parts
    from sk_tracking.params import ParameterError, Params, parse_float

    get = Params(lookup).raw

    data_dir = get('data_dir', DEFAULT_DATA_DIR)
    if not isinstance(data_dir, str) or not data_dir.strip():
        raise ParameterError('parameter data_dir must be a folder path, got %r' % (data_dir,))
    try:
        project = check_project_name(get('project', 'demo'))
    except DatasetError as exc:
        raise ParameterError('parameter project: %s' % exc) from None
    required = get('required_parts', '')
    try:
        required_parts = parse_parts(required) if required not in ('', None, []) else ()
    except LayoutError as exc:
        raise ParameterError('parameter required_parts: %s' % exc) from None
    return LoggerConfig(
        data_dir=expand_data_dir(data_dir), project=project, required_parts=required_parts,
        flush_period_s=parse_float(get('flush_period_s', 1.0), 'flush_period_s', minimum=0.001),
        source_name=str(get('source_name', '')))
