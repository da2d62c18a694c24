"""Labelled landmark datasets on disk: the CSV file, its metadata, checks and summaries.

A project ``NAME`` in a data directory is two files:

- ``NAME.csv``: the header ``class,x1,y1,z1,v1,...,xN,yN,zN,vN`` (the original
  project's format, :meth:`sk_tracking.perception.layout.Layout.csv_header`) and one row per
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
import warnings

import numpy as np

from sk_tracking.core import paths
from sk_tracking.perception.layout import Layout, LayoutError

#: The metadata format this module writes.
FORMAT_VERSION = 1

#: Where user data goes when nothing else is said (expanded at run time).
DEFAULT_DATA_DIR = '~/.ros/sk_tracking'

#: Skip reason for a frame without a class label.
SKIP_UNLABELLED = 'unlabelled'

#: Skip reason for a frame whose layout is not the file's.
SKIP_OTHER_LAYOUT = 'other layout'

#: Skip reason for a frame whose class name has a control character (see
#: :func:`class_name_problem`): it would be cut or split by CSV readers.
SKIP_BAD_CLASS = 'bad class name'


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
        DatasetError: for an empty name, a path separator, a leading dot, a control
            character, or a name too long for a file name (with ``.json`` added).
    """
    name = str(project).strip()
    if not name or '/' in name or '\\' in name or name.startswith('.'):
        raise DatasetError('project name %r must be a plain file name (no "/", no leading ".")' % (project,))
    if any(ord(ch) < 32 or ord(ch) == 127 for ch in name):
        raise DatasetError('project name %r has a control character' % (name,))
    n_bytes = len(os.fsencode(name + '.json'))
    if n_bytes > paths.DEFAULT_NAME_MAX:
        raise DatasetError('project name of %d characters is too long: with ".json" it takes %d bytes, '
                           'a file name holds at most %d' % (len(name), n_bytes, paths.DEFAULT_NAME_MAX))
    return name


def project_paths(data_dir, project, allow_outside=False):
    """The (csv_path, json_path) of ``project`` in ``data_dir`` (expanded), checked for writing.

    Both paths go through :func:`sk_tracking.core.paths.writable_path`: a symlink out of the
    data directory (unless ``allow_outside``), a folder in the file's place or a data
    directory that is a file is refused here, before anything is recorded. Both come
    back with symlinks resolved, each on its own: pass both to :class:`DatasetWriter`,
    since a symlinked ``<project>.csv`` has its metadata at ``<project>.json`` in the data
    directory (where readers of ``<data_dir>/<project>.csv`` look), not beside the link's
    target.

    Args:
        data_dir: the data directory (``~`` and variables are expanded).
        project: the project name (a plain file name, see :func:`check_project_name`).
        allow_outside: accept project files that resolve outside ``data_dir`` (the
            user's explicit ``--allow-outside`` / ``allow_outside_data_dir``).

    Raises:
        DatasetError: for a bad project name or a path that cannot be written.
    """
    name = check_project_name(project)
    root = expand_data_dir(data_dir)
    try:
        return tuple(paths.writable_path(name + ext, root, allow_outside, what='project file')
                     for ext in ('.csv', '.json'))
    except paths.PathError as exc:
        raise DatasetError(str(exc)) from None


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
    problem = _metadata_problem(meta)
    if problem:
        raise DatasetError('%s: metadata %s' % (json_path, problem))
    return meta


def _is_count(value):
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _metadata_problem(meta):
    """What is wrong with the shape of a format-1 metadata dict, or None."""
    parts = meta.get('parts')
    if parts is not None and not (isinstance(parts, list) and all(isinstance(p, str) for p in parts)):
        return 'parts must be a list of part names, got %r' % (parts,)
    classes = meta.get('classes')
    if classes is not None and not (isinstance(classes, dict) and all(_is_count(n) for n in classes.values())):
        return 'classes must map class names to row counts, got %r' % (classes,)
    sources = meta.get('sources')
    if sources is None:
        return None
    if not isinstance(sources, list):
        return 'sources must be a list, got %r' % (sources,)
    for source in sources:
        if not (isinstance(source, dict) and isinstance(source.get('name'), str)
                and _is_count(source.get('first_row')) and _is_count(source.get('n_rows'))):
            return 'source %r needs a name, first_row >= 0 and n_rows >= 0' % (source,)
    return None


def write_metadata(json_path, meta):
    """Writes ``meta`` atomically (temporary file, then rename), so a reader never sees half.

    Raises:
        OSError: when the file cannot be written (the temporary file is removed).
    """
    try:
        paths.atomic_write_text(json_path, json.dumps(meta, indent=1) + '\n')
    except paths.PathError as exc:
        raise OSError(getattr(exc.__cause__, 'errno', None), str(exc)) from exc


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
        layout: the :class:`~sk_tracking.perception.layout.Layout` of every row.
        source_name: what the rows of this session come from (a video, a topic, a bag);
            recorded as one entry of the metadata's ``sources``.
        required_parts: parts that must be present in a frame for it to be written;
            frames missing one are skipped and counted under ``missing PART``.
        flush_period_s: longest time rows stay in the buffer (> 0).
        clock: monotonic time source in seconds (injectable for tests).
        json_path: the metadata file; default: ``csv_path`` with ``.json``. Give the
            second path of :func:`project_paths` (both checked there).

    Raises:
        HeaderMismatchError: the existing CSV has another header.
        WriteFailedError: the header could not be written (disk full).
        DatasetError: unreadable metadata, metadata of other parts, a CSV shorter than its
            metadata says, or a required part not in ``layout``.
    """

    def __init__(self, csv_path, layout, source_name, required_parts=(), flush_period_s=1.0,
                 clock=time.monotonic, json_path=None):
        if not flush_period_s > 0:
            raise DatasetError('flush_period_s must be > 0, got %r' % (flush_period_s,))
        self.csv_path = os.path.abspath(csv_path)
        self.json_path = os.path.abspath(json_path) if json_path else metadata_path(self.csv_path)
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
        # What existed before, so that a session that writes nothing can leave nothing.
        self._created = (not os.path.lexists(self.csv_path), not os.path.lexists(self.json_path))
        exists = os.path.exists(self.csv_path) and os.path.getsize(self.csv_path) > 0
        labels = []
        if exists:
            found = scan(self.csv_path, values=False)
            if found.header_error and not found.header:
                raise DatasetError('%s: %s' % (self.csv_path, found.header_error))
            # The header is compared before anything is cut: a file of another layout
            # is refused exactly as it is.
            if found.header != self.header:
                raise HeaderMismatchError(
                    '%s has layout %s; the rows to append have layout %s: refusing to mix '
                    'layouts in one file (choose another project or the same parts)'
                    % (self.csv_path, describe_header(found.header, meta and meta.get('parts')),
                       layout.describe()))
            if found.torn is not None:
                line, n_bytes = found.torn
                with open(self.csv_path, 'r+b') as f:
                    f.truncate(os.path.getsize(self.csv_path) - n_bytes)
                self.repaired = ('cut the partial last line %d (%d bytes) of %s (a recording stopped in the '
                                 'middle of a row)' % (line, n_bytes, self.csv_path))
            labels = found.labels
        if meta is not None and tuple(meta.get('parts', ())) != layout.parts:
            raise DatasetError('%s records parts %s, the rows have parts %s'
                               % (self.json_path, ','.join(meta.get('parts', ())), ','.join(layout.parts)))
        before = json.dumps(meta, sort_keys=True) if meta is not None else None
        self._meta = self._reconcile(meta, exists, labels)
        # The metadata is rewritten only when it changes: a session that writes nothing
        # leaves an existing project byte for byte as it was.
        self._meta_dirty = before is None or json.dumps(self._meta, sort_keys=True) != before
        self.first_row = sum(self._meta['classes'].values())

        os.makedirs(os.path.dirname(self.csv_path), exist_ok=True)
        needs_newline = exists and not self._ends_with_newline()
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
            self._remove_created()  # not even the header fitted: leave no empty project behind
            raise

    def _ends_with_newline(self):
        with open(self.csv_path, 'rb') as f:
            f.seek(0, os.SEEK_END)
            if f.tell() == 0:
                return True
            f.seek(-1, os.SEEK_END)
            return f.read(1) == b'\n'

    def _reconcile(self, meta, exists, rows):
        """Metadata that accounts for every row already in the CSV (``rows``: their classes)."""
        now = utc_now_iso()
        if meta is None:
            meta = {'format': FORMAT_VERSION, 'project': os.path.splitext(os.path.basename(self.csv_path))[0],
                    'parts': list(self.layout.parts), 'n_values': self.layout.n_values,
                    'classes': {}, 'sources': [], 'mediapipe_version': mediapipe_version(),
                    'created': now, 'updated': now}
        if not exists:
            meta['classes'], meta['sources'] = {}, []
            return meta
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
        if class_name_problem(label):
            self.skipped[SKIP_BAD_CLASS] += 1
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
            if data or self._meta_dirty:
                write_metadata(self.json_path, self.metadata())
                self._meta_dirty = False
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

    def discard_if_empty(self):
        """Closes, then removes the project files this writer created if no row was written.

        A failed or empty session then leaves no header-only project behind; files that
        existed before are never removed.

        Returns:
            True when the files were removed.
        """
        try:
            self.close()
        except WriteFailedError:
            pass  # nothing written either way; the files go below when this writer made them
        if self.rows_written:
            return False
        return self._remove_created()

    def _remove_created(self):
        """Removes the project files this writer created; True if it removed any."""
        removed = False
        for path, created in zip((self.csv_path, self.json_path), self._created):
            if created and os.path.exists(path):
                os.remove(path)
                removed = True
        return removed

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# --- reading: one reader for the dataset CSV and its metadata ---------------------------

#: Largest magnitude a landmark value may have. MediaPipe's normalised coordinates lie
#: near [0, 1] (a little outside for a landmark beyond the image edge), visibility in
#: [0, 1]; a value a thousand image widths away is a broken file, and values like 1e308
#: overflow the scaler into NaN, so they are refused like text.
MAX_ABS_VALUE = 1000.0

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


def class_name_problem(name):
    """Why ``name`` cannot be a class, or None when it can.

    A class is one plain CSV field: not empty, no control characters (a NUL or a line
    break in a class name is cut or split by CSV readers, which merges classes).
    """
    if not name:
        return 'empty class'
    bad = [ch for ch in name if ord(ch) < 32 or ord(ch) == 127]
    if bad:
        return 'class %r has a control character (%r)' % (name, bad[0])
    return None


def _read_bytes(csv_path):
    """The bytes of a dataset CSV.

    Raises:
        DatasetError: when the file cannot be opened or read (missing, a folder).
    """
    if os.path.exists(csv_path) and not os.path.isdir(csv_path) and not os.path.isfile(csv_path):
        # A FIFO or a device (/dev/zero) would be read forever.
        raise DatasetError('%s: not a regular file' % csv_path)
    try:
        with open(csv_path, 'rb') as f:
            return f.read()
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


def _meta_parts(meta):
    """The metadata's parts as a tuple, or None; DatasetError when they are not a list of names."""
    parts = meta.get('parts') if meta else None
    if parts in (None, []):
        return None
    if not isinstance(parts, list) or not all(isinstance(p, str) for p in parts):
        raise DatasetError('metadata parts must be a list of part names, got %r' % (parts,))
    return tuple(parts)


def _motion_frames(meta):
    """Frames per row of a motion dataset (metadata ``kind: motion``), 0 otherwise."""
    if not meta or meta.get('kind') != 'motion':
        return 0
    n_frames = meta.get('n_frames')
    if isinstance(n_frames, bool) or not isinstance(n_frames, int) or n_frames < 1:
        raise DatasetError('a motion dataset needs n_frames >= 1 in its metadata, got %r' % (n_frames,))
    return n_frames


def _column_names(n_landmarks):
    return ['%s%d' % (c, i) for i in range(1, n_landmarks + 1) for c in 'xyzv']


def _header_layout(header, meta, parts):
    """(layout, expected header) for a header row, or raises DatasetError saying what is wrong."""
    if not header:
        raise DatasetError('the file is empty (no header)')
    if header[0] != 'class':
        raise DatasetError('the first column must be "class", got %r' % header[0])
    n_values = len(header) - 1
    meta_parts = _meta_parts(meta)
    n_frames = _motion_frames(meta)
    try:
        if n_frames:
            layout = Layout(meta_parts or ('right_hand',))
            expected = ['class'] + _column_names(n_frames * layout.n_landmarks)
            if n_values != n_frames * layout.n_values:
                raise DatasetError('%d values per row, but n_frames %d of %s needs %d'
                                   % (n_values, n_frames, ','.join(layout.parts), n_frames * layout.n_values))
        else:
            if meta_parts:
                layout = Layout.from_width(n_values, meta_parts)
                if parts is not None and Layout(parts) != layout:
                    raise DatasetError('--parts %s disagree with the metadata, which says %s'
                                       % (','.join(Layout(parts).parts), ','.join(layout.parts)))
            else:
                layout = Layout.from_width(n_values, parts)
            expected = layout.csv_header()
    except LayoutError as exc:
        raise DatasetError('header: %s' % exc) from None
    if header != expected:
        bad = next(i for i, (a, b) in enumerate(zip(header, expected)) if a != b)
        raise DatasetError('column %d is %r, expected %r' % (bad + 1, header[bad], expected[bad]))
    return layout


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
        result.layout = _header_layout(result.header, result.metadata, parts)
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
            (width, class, values that are not numbers or out of range), or sources
            that do not fit the rows. The message names the file and the lines.
    """
    if not os.path.isfile(csv_path):
        raise DatasetError('%s: no such file' % csv_path)
    if os.path.getsize(csv_path) == 0:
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
    if found.torn is not None:
        warnings.warn('%s: line %d: %s' % (csv_path, found.torn[0], PARTIAL_LINE), DatasetWarning, stacklevel=2)
    metadata = found.metadata or {}
    groups = groups_from_sources(metadata.get('sources') or [], found.n_rows, csv_path)
    return Dataset(found.X, np.array(found.labels, dtype=str) if found.labels else np.array([], dtype=str),
                   found.layout, groups, metadata, csv_path)


def validate(csv_path, max_problems=100):
    """Checks a dataset CSV row by row, and its metadata when present.

    Findings: a bad header; rows of the wrong width; empty classes or classes with
    control characters; values that are not finite numbers or out of range (the first
    per row, with its column name); bytes that are not UTF-8; a torn last line;
    metadata that disagrees with the file. The header is line 1.

    Args:
        csv_path: the CSV file.
        max_problems: stop listing after this many (the rest are counted).

    Returns:
        (problems, n_rows): a list of :class:`Problem` (empty: valid) and the number of
        data rows read.

    Raises:
        DatasetError: if the file cannot be opened.
    """
    found = scan(csv_path)
    problems = list(found.problems)
    if found.torn is not None:
        problems.append(Problem(found.torn[0], PARTIAL_LINE))
    meta = found.metadata
    if meta is not None and found.header_error is None:
        if dict(found.classes) != meta.get('classes'):
            problems.append(Problem(0, 'metadata classes %s differ from the rows %s'
                                    % (meta.get('classes'), dict(sorted(found.classes.items())))))
        end = 0
        sources = meta.get('sources', [])
        for source in sources if isinstance(sources, list) else [{'name': repr(sources)}]:
            source = source if isinstance(source, dict) else {'name': repr(source)}
            first, count = source.get('first_row'), source.get('n_rows', 0)
            if first != end:
                problems.append(Problem(0, 'metadata source %r starts at row %r, expected %d'
                                        % (source.get('name'), first, end)))
            if isinstance(first, int) and isinstance(count, int):
                end = first + count
        if end != found.n_rows:
            problems.append(Problem(0, 'metadata sources cover %d rows, the file has %d' % (end, found.n_rows)))
    problems.sort(key=lambda p: p.line)
    if len(problems) > max_problems:
        extra = len(problems) - max_problems
        problems = problems[:max_problems] + [Problem(0, '%d more problems not listed' % extra)]
    return problems, found.n_rows


def info(csv_path):
    """A summary of a dataset CSV: layout, row count, per-class counts, sources.

    Returns:
        dict with ``csv``, ``parts`` (None when the header fits no single layout),
        ``n_values``, ``n_rows``, ``classes`` (counted from the rows) and, from the
        metadata when present, ``sources``, ``mediapipe_version``, ``created``, ``updated``.

    Raises:
        DatasetError: if the file cannot be read or is not a dataset CSV.
    """
    found = scan(csv_path, values=False)
    if not found.header or found.header[0] != 'class':
        raise DatasetError('%s is not a dataset CSV: %s' % (csv_path, found.header_error))
    meta_problems = [p for p in found.problems if p.line == 0]
    if meta_problems:
        raise DatasetError(meta_problems[0].message)
    out = {'csv': os.path.abspath(csv_path),
           'parts': list(found.layout.parts) if found.layout else None,
           'n_values': len(found.header) - 1,
           'n_rows': found.n_rows,
           'classes': dict(sorted(found.classes.items()))}
    if found.metadata is not None:
        for key in ('sources', 'mediapipe_version', 'created', 'updated'):
            out[key] = found.metadata.get(key)
    return out


LoggerConfig = collections.namedtuple('LoggerConfig', [
    'data_dir', 'project', 'required_parts', 'flush_period_s', 'source_name', 'csv_path', 'json_path',
    'allow_outside_data_dir'])


def logger_config(lookup):
    """The CSV logger node's configuration from its parameters.

    Parameters: ``data_dir`` (default :data:`DEFAULT_DATA_DIR`, expanded here, at run
    time), ``project`` (default ``demo``), ``required_parts`` (comma list, default none),
    ``flush_period_s`` (default 1.0), ``source_name`` (default: the topic, as the node
    passes it), ``allow_outside_data_dir`` (default false: project files that resolve,
    through a symlink, outside ``data_dir`` are refused). The project files are checked
    for writing here (see :func:`project_paths`), so the node refuses a bad one before
    it subscribes.

    Args:
        lookup: callable name -> value or :data:`sk_tracking.core.params.MISSING`.

    Raises:
        ParameterError: naming the first bad parameter.
    """
    from sk_tracking.perception.layout import parse_parts
    from sk_tracking.core.params import ParameterError, Params, parse_enable, parse_float

    get = Params(lookup).raw

    data_dir = get('data_dir', DEFAULT_DATA_DIR)
    if not isinstance(data_dir, str) or not data_dir.strip():
        raise ParameterError('parameter data_dir must be a folder path, got %r' % (data_dir,))
    try:
        paths.check_data_dir(expand_data_dir(data_dir))
    except paths.PathError as exc:
        raise ParameterError('parameter data_dir: %s' % exc) from None
    allow_outside = parse_enable(get('allow_outside_data_dir', False), 'allow_outside_data_dir')
    try:
        project = check_project_name(get('project', 'demo'))
        csv_path, json_path = project_paths(data_dir, project, allow_outside)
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
        source_name=str(get('source_name', '')), csv_path=csv_path, json_path=json_path,
        allow_outside_data_dir=allow_outside)
