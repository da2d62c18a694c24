"""Appending labelled rows to a project (the logger's parameters: :mod:`sk_tracking.data.logger_config`).

:class:`DatasetWriter` appends to a project: the file stays open and buffered, is
flushed at least every ``flush_period_s`` and on :meth:`DatasetWriter.close`, and is
never mixed: an existing file whose header differs is refused, untouched.

This module is plain Python; it never imports rospy or mediapipe."""

import collections
import csv
import io
import json
import os
import time
from typing import Any, Callable, Counter, Dict, List, Optional, Sequence

import numpy as np

from sk_tracking.core import paths
from sk_tracking.data.class_names import class_name_problem
from sk_tracking.data.dataset import scan
from sk_tracking.data.dataset_header import describe_header
from sk_tracking.data.metadata import (metadata_path, mediapipe_version, utc_now_iso, read_metadata,
                                       write_metadata)
from sk_tracking.data.project import FORMAT_VERSION, DatasetError, HeaderMismatchError, WriteFailedError
from sk_tracking.perception.layout import NOBODY, Layout, LayoutError


#: Skip reason for a frame without a class label.
SKIP_UNLABELLED = 'unlabelled'

#: Skip reason for a frame whose layout is not the file's.
SKIP_OTHER_LAYOUT = 'other layout'

#: Skip reason for a frame whose class name :func:`class_name_problem` refuses (the one
#: check ``record``, ``train`` and ``dataset validate`` make too): a control character,
#: a comma or quote, spaces at either end, a formula's first character, too long.
SKIP_BAD_CLASS = 'bad class name'

#: Skip reason for a frame in which no part is a detection ("nobody" is never a class):
#: every part absent, all zero or degenerate (see :meth:`Layout.frame_problems`).
#: Frames with a degenerate part are counted as ``degenerate PART``, frames missing a
#: required part as ``missing PART``.
SKIP_NOBODY = NOBODY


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
            frames missing one are skipped and counted under ``missing PART``. Whatever
            they are, a frame in which no part is a detection (``nobody found``) or one
            with a degenerate part (all zero though flagged present, or every landmark
            in one point: ``degenerate PART``) is never written.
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

    def __init__(self, csv_path: str, layout: Layout, source_name: str, required_parts: Sequence[str] = (),
                 flush_period_s: float = 1.0, clock: Callable[[], float] = time.monotonic,
                 json_path: Optional[str] = None):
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
        self.classes: Counter = collections.Counter()
        self.skipped: Counter = collections.Counter()
        self.closed = False
        self.failed: Optional[WriteFailedError] = None  # once a flush failed
        self.lost_rows = 0
        self.repaired = None  # what was cut from a torn file on opening
        self.refused_class = None  # why the last write's class was refused (class_name_problem), or None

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

        paths.make_parent(self.csv_path)
        needs_newline = exists and not self._ends_with_newline()
        # Unbuffered file, rows buffered here: a flush then writes whole rows or, when it
        # fails, can be undone exactly (a library buffer would keep half a row to retry).
        self._file = open(self.csv_path, 'ab', buffering=0)
        self._committed_size = os.fstat(self._file.fileno()).st_size
        self._committed_classes: Counter = collections.Counter()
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

    def write(self, label: str, h_key: Sequence[float], present: Optional[Sequence[bool]] = None,
              layout: Optional[Layout] = None) -> bool:
        """Appends one frame, unless it is skipped.

        Args:
            label: the class; an empty label skips the frame (``unlabelled``).
            h_key: the ``layout.n_values`` numbers of the frame.
            present: per-part presence flags (needed when parts are required; without
                them a part whose values are all zero counts as absent).
            layout: the frame's layout when it may differ from the file's; a different
                one skips the frame (``other layout``) instead of mixing layouts.

        Returns:
            True when the row was written (to the buffer), False when skipped: no
            label, a bad class name, another layout, a required part missing, a
            degenerate part, or nobody found (see :meth:`Layout.frame_problems`).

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
        self.refused_class = class_name_problem(label)
        if self.refused_class:
            self.skipped[SKIP_BAD_CLASS] += 1
            return False
        if layout is not None and layout != self.layout:
            self.skipped[SKIP_OTHER_LAYOUT] += 1
            return False
        if self._required_index and present is None:
            raise LayoutError('presence flags are needed to check required parts %s'
                              % ','.join(self.required_parts))
        if len(h_key) != self.layout.n_values:
            raise LayoutError('H_Key has %d values, layout %s needs %d'
                              % (len(h_key), ','.join(self.layout.parts), self.layout.n_values))
        problem = self.layout.frame_problems(h_key, None if present is None else list(present),
                                             self.required_parts)
        if problem:  # nobody in the frame, or a broken part: never a row of a class
            self.skipped[problem] += 1
            return False
        row: List[Any] = [label]
        row.extend(h_key)
        self._csv.writerow(row)
        self.rows_written += 1
        self.classes[label] += 1
        if self._clock() - self._last_flush >= self.flush_period_s:
            self.flush()
        return True

    def flush_if_due(self) -> None:
        """Flushes when ``flush_period_s`` has passed since the last flush (for timers)."""
        if not self.closed and self.failed is None and self._clock() - self._last_flush >= self.flush_period_s:
            self.flush()

    def flush(self) -> None:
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

    def metadata(self) -> Dict[str, Any]:
        """The metadata dict as it stands, this session's rows included."""
        meta = dict(self._meta)
        classes: Counter = collections.Counter(meta['classes'])
        classes.update(self.classes)
        meta['classes'] = dict(sorted(classes.items()))
        meta['sources'] = list(meta['sources'])
        if self.rows_written:
            meta['sources'].append({'name': self.source_name, 'first_row': self.first_row,
                                    'n_rows': self.rows_written,
                                    'classes': dict(sorted(self.classes.items()))})
        meta['updated'] = utc_now_iso()
        return meta

    def summary(self) -> Dict[str, Any]:
        """This session's counts: rows written per class and frames skipped per reason."""
        return {'csv': self.csv_path, 'source': self.source_name, 'rows_written': self.rows_written,
                'first_row': self.first_row, 'classes': dict(sorted(self.classes.items())),
                'skipped': dict(sorted(self.skipped.items()))}

    def close(self) -> None:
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

    def discard_if_empty(self) -> bool:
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

    def __enter__(self) -> 'DatasetWriter':
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def save_dataset(path: str, X: Any, y: Sequence[str], layout: Layout) -> str:
    """Writes rows in the CSV format (header ``class,x1,...``, no metadata); for tests and tools.

    The recorder's :class:`DatasetWriter` is the normal writer; this one exists so
    that derived data (augmented rows, synthetic sets) uses the same format.
    """
    import pandas as pd

    from sk_tracking.core.paths import atomic_write
    frame = pd.DataFrame(np.asarray(X, dtype=np.float64), columns=layout.column_names())
    frame.insert(0, 'class', list(y))
    with atomic_write(path, newline='') as f:
        frame.to_csv(f, index=False, float_format='%.6f')
    return path
