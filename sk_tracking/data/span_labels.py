"""Labelled time spans (a LABELS.csv of ``start_s,end_s,class`` rows): the class of a time.

:class:`SpanLabels` reads a LABELS.csv and tells the class of a video or bag time
(``record --labels``, ``evaluate``); :meth:`SpanLabels.hold_back` splits it by time for
the demo's held-back frames.

This module never imports rospy.
"""

import bisect
import collections
import csv
import io
import math
from typing import Iterable, List, Tuple

from sk_tracking.core import files
from sk_tracking.core.errors import DataError
from sk_tracking.data.class_names import class_name_problem

Span = collections.namedtuple('Span', ['start_s', 'end_s', 'label'])


class LabelsError(DataError):
    """A labels file cannot be used. The message names the file and line."""


class SpanLabels:
    """Time spans with a class each; :meth:`label_at` gives the class of a time.

    A span holds times ``start_s <= t < end_s``. Spans may not overlap.

    Args:
        spans: :class:`Span` tuples (any order).

    Raises:
        LabelsError: for an empty span, overlapping spans or an empty class.
    """

    def __init__(self, spans: Iterable[Span], origin: str = 'labels'):
        self.spans = sorted(spans)
        for span in self.spans:
            if not span.end_s > span.start_s:
                raise LabelsError('%s: span %g-%g of %s is empty' % (origin, span.start_s, span.end_s, span.label))
            if not span.label:
                raise LabelsError('%s: span %g-%g has no class' % (origin, span.start_s, span.end_s))
        for a, b in zip(self.spans, self.spans[1:]):
            if b.start_s < a.end_s:
                raise LabelsError('%s: spans %g-%g (%s) and %g-%g (%s) overlap'
                                  % (origin, a.start_s, a.end_s, a.label, b.start_s, b.end_s, b.label))
        self._starts = [s.start_s for s in self.spans]

    @classmethod
    def from_csv(cls, path: str) -> 'SpanLabels':
        """Reads ``start_s,end_s,class`` rows; a first row naming those columns is a header.

        The file is UTF-8 (a byte-order mark is dropped); class names follow the rules
        of :func:`parse_classes`.

        Raises:
            LabelsError: naming the file and line of a bad row, or of the first byte
                that is not UTF-8; OSError if unreadable.
        """
        spans: List[Span] = []
        try:  # a FIFO would block for good, /dev/zero never ends: refused by name
            data = files.read_bytes(path, files.MAX_METADATA_BYTES)
        except (files.NotRegularFileError, files.FileTooLargeError) as exc:
            raise LabelsError('%s: %s' % (path, exc.strerror)) from None
        try:
            text = data.decode('utf-8-sig')
        except UnicodeDecodeError as exc:
            raise LabelsError('%s line %d: byte 0x%02x is not UTF-8 text (the file must be UTF-8)'
                              % (path, data.count(b'\n', 0, exc.start) + 1, data[exc.start])) from None
        reader = csv.reader(io.StringIO(text, newline=''))
        try:
            for row in reader:
                line = reader.line_num
                cells = [c.strip() for c in row]
                if not cells or all(not c for c in cells) or cells[0].startswith('#'):
                    continue
                if line == 1 and cells[:3] == ['start_s', 'end_s', 'class']:
                    continue
                if len(cells) != 3:
                    raise LabelsError('%s line %d: expected start_s,end_s,class, got %d fields'
                                      % (path, line, len(cells)))
                try:
                    start_s, end_s = float(cells[0]), float(cells[1])
                except ValueError:
                    raise LabelsError('%s line %d: start_s and end_s must be seconds, got %r, %r'
                                      % (path, line, cells[0], cells[1])) from None
                if not (math.isfinite(start_s) and math.isfinite(end_s)):
                    raise LabelsError('%s line %d: start_s and end_s must be finite seconds, got %r, %r'
                                      % (path, line, cells[0], cells[1]))
                problem = class_name_problem(cells[2])
                if problem and cells[2]:
                    raise LabelsError('%s line %d: %s' % (path, line, problem))
                spans.append(Span(start_s, end_s, cells[2]))
        except csv.Error as exc:
            raise LabelsError('%s line %d: not readable as CSV: %s' % (path, reader.line_num, exc)) from None
        if not spans:
            raise LabelsError('%s holds no start_s,end_s,class rows' % path)
        return cls(spans, origin=path)

    @property
    def classes(self) -> Tuple[str, ...]:
        """The class names in order of first appearance in time."""
        return tuple(collections.OrderedDict((s.label, None) for s in self.spans))

    @property
    def end_s(self) -> float:
        """The end of the last span."""
        return self.spans[-1].end_s

    def label_at(self, t_s: float) -> str:
        """The class of the span holding ``t_s``, or '' outside every span."""
        i = bisect.bisect_right(self._starts, t_s) - 1
        if i >= 0 and t_s < self.spans[i].end_s:
            return self.spans[i].label
        return ''

    def hold_back(self, fraction: float) -> Tuple['SpanLabels', 'SpanLabels']:
        """Splits the labels by time: the last ``fraction`` of each class's labelled time is held back.

        Frames of one take next to each other are near-duplicates, so a random split of
        them overstates accuracy; the held-back part is the latest stretch of every
        class (walking its spans from the last, cutting the one the cut falls in), which
        a model trained on the rest has not seen.

        Args:
            fraction: of each class's labelled seconds, in (0, 1).

        Returns:
            (kept, held_back): two :class:`SpanLabels`.

        Raises:
            LabelsError: on a fraction outside (0, 1).
        """
        if not 0.0 < fraction < 1.0:
            raise LabelsError('the held-back fraction must be within (0, 1), got %r' % (fraction,))
        kept: List[Span] = []
        held: List[Span] = []
        for name in self.classes:
            spans = [s for s in self.spans if s.label == name]
            remaining_s = fraction * sum(s.end_s - s.start_s for s in spans)
            for span in reversed(spans):
                length_s = span.end_s - span.start_s
                if remaining_s <= 0:
                    kept.append(span)
                elif remaining_s >= length_s:
                    held.append(span)
                    remaining_s -= length_s
                else:
                    cut_s = round(span.end_s - remaining_s, 6)
                    kept.append(Span(span.start_s, cut_s, name))
                    held.append(Span(cut_s, span.end_s, name))
                    remaining_s = 0.0
        return SpanLabels(kept, 'kept labels'), SpanLabels(held, 'held-back labels')

    def to_csv_text(self) -> str:
        """The spans as a LABELS.csv (``start_s,end_s,class`` header and rows), readable by :meth:`from_csv`."""
        return ''.join(['start_s,end_s,class\n'] + ['%r,%r,%s\n' % (s.start_s, s.end_s, s.label) for s in self.spans])
