"""Which class a frame belongs to while recording: a timed schedule, or labelled time spans.

- :class:`RecordingSchedule` labels live frames class by class without a keyboard:
  a countdown, then ``samples_per_class`` labelled frames, then the next class's
  countdown, until every class is done. It is a plain state machine driven by the time
  passed in (no threads, no ROS), so the publisher node, the ``record`` command and the
  tests drive it alike.
- :class:`SpanLabels` reads a LABELS.csv of ``start_s,end_s,class`` rows and tells the
  class of a video or bag time.
- :func:`bag_prefix` checks where a session's rosbag goes (``record.launch bag:=true``).
- :func:`ask_interactively` keeps the original project's prompts (project name, number
  of positions, their names) for people who like them; nothing calls it by default.

This module never imports rospy.
"""

import bisect
import collections
import csv
import io
import math
import os
import time
from typing import Any, Callable, Optional

from sk_tracking.core import files, paths
from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.core.params import ParameterError
from sk_tracking.data.dataset import CLASS_NAME_RULE, class_name_problem
from sk_tracking.data.project import check_project_name, DatasetError, expand_data_dir

COUNTDOWN = 'countdown'
RECORDING = 'recording'
DONE = 'done'

Progress = collections.namedtuple('Progress', [
    'state', 'class_index', 'class_name', 'samples', 'samples_per_class', 'n_classes', 'remaining_s'])
Progress.__doc__ = """Where a schedule stands.

Attributes:
    state: ``countdown``, ``recording`` or ``done``.
    class_index: 0-based index of the current class (``n_classes`` when done).
    class_name: the current class ('' when done).
    samples: frames labelled so far for the current class.
    samples_per_class: frames to label per class.
    n_classes: number of classes.
    remaining_s: seconds left in the countdown (0 outside it).
"""


#: The holistic publisher's recording schedule (``record.launch``): one class after another,
#: each after a countdown, without a keyboard. Read by :func:`schedule_from_params` and,
#: for its numbers, by :class:`RecordingSchedule` itself (the ``record`` command's too).
SCHEDULE_PARAMETERS = Declaration('recording schedule', [
    Parameter('classes', 'value', '', 'comma list of the classes to record in turn ("": label every frame with name)'),
    Parameter('samples_per_class', 'integer', 100, 'labelled frames per class', minimum=1),
    Parameter('countdown', 'number', 3.0, 'unlabelled time before each class, to take the position', minimum=0.0,
              unit='s'),
])


def parse_classes(value, name='classes'):
    """Reads a list of class names: a comma-separated string or a sequence.

    Raises:
        ParameterError: naming ``name`` for an empty list, a repeated name, or a name
            :func:`sk_tracking.data.dataset.class_name_problem` refuses (the one check of
            class names: spaces around the commas of a list are the list's, not the names').
    """
    if isinstance(value, str):
        names = [c.strip() for c in value.split(',')]
        if names == ['']:
            names = []
    elif isinstance(value, (list, tuple)):
        names = [str(c).strip() for c in value]
    else:
        raise ParameterError('parameter %s must be a list of class names, got %r' % (name, value))
    if not names:
        raise ParameterError('parameter %s is empty: give at least one class name' % name)
    for c in names:
        problem = class_name_problem(c)
        if problem:
            raise ParameterError('parameter %s: %s (%s)' % (name, problem, CLASS_NAME_RULE))
    if len(set(names)) != len(names):
        raise ParameterError('parameter %s lists a class twice: %s' % (name, ','.join(names)))
    return tuple(names)


def parse_count(value, name, minimum=1):
    """Reads a whole number >= ``minimum`` typed at a prompt, naming ``name`` when it is not one."""
    if isinstance(value, bool) or isinstance(value, float) and not value.is_integer():
        raise ParameterError('parameter %s must be a whole number, got %r' % (name, value))
    try:
        number = int(str(value).strip()) if isinstance(value, str) else int(value)
    except (TypeError, ValueError):
        raise ParameterError('parameter %s must be a whole number, got %r' % (name, value)) from None
    if number < minimum:
        raise ParameterError('parameter %s must be >= %d, got %d' % (name, minimum, number))
    return number


class RecordingSchedule:
    """Labels frames class by class: countdown, N samples, next class, ..., done.

    Call :meth:`label` once per frame with the frame's time; it returns the class to
    label that frame with, or '' while counting down and after the last class. Every
    labelled frame counts as one sample; a frame in which nobody was found (``usable``
    false) gets no label and does not count, so each class ends with its samples.

    Args:
        classes: class names, in recording order.
        samples_per_class: labelled frames per class (>= 1).
        countdown_s: seconds of unlabelled frames before each class (>= 0), for the
            person to take the position.
        log: optional callable receiving one line of text at each transition.

    Raises:
        ParameterError: for an empty class list or out-of-range numbers.
    """

    def __init__(self, classes, samples_per_class, countdown_s, log=None):
        self.classes = parse_classes(classes)
        given = {'samples_per_class': samples_per_class, 'countdown': countdown_s}
        numbers = SCHEDULE_PARAMETERS.read(lambda name: given[name], names=given)
        self.samples_per_class, self.countdown_s = numbers.samples_per_class, numbers.countdown
        self._log = log or (lambda text: None)
        self._index = 0
        self._samples = 0
        self._countdown_end_s = None  # set by the first frame's time
        self._state = COUNTDOWN
        self._now_s = None
        self.counts = collections.OrderedDict((c, 0) for c in self.classes)

    @property
    def done(self):
        """True once every class has its samples."""
        return self._state == DONE

    def recording_at(self, now_s):
        """True when a frame at ``now_s`` would be labelled (not counting down, not done)."""
        if self._state == DONE:
            return False
        if self._countdown_end_s is None or self._state == COUNTDOWN:
            return self._countdown_end_s is not None and now_s >= self._countdown_end_s
        return True

    def label(self, now_s, usable=True):
        """The class for a frame at ``now_s`` (seconds, monotonic), advancing the schedule.

        Args:
            now_s: the frame's time.
            usable: False when nobody was found in the frame: it gets no label and is not
                counted (the countdown still advances).
        """
        self._now_s = now_s
        if self._state == DONE:
            return ''
        if self._countdown_end_s is None:
            self._start_countdown(now_s)
        if self._state == COUNTDOWN:
            if now_s < self._countdown_end_s:
                return ''
            self._state = RECORDING
            self._log('recording %s (%d/%d): %d samples'
                      % (self.current_class, self._index + 1, len(self.classes), self.samples_per_class))
        name = self.current_class
        if not usable:
            return ''
        self._samples += 1
        self.counts[name] += 1
        if self._samples >= self.samples_per_class:
            self._index += 1
            self._samples = 0
            if self._index >= len(self.classes):
                self._state = DONE
                self._log('done: %s' % ', '.join('%s %d' % kv for kv in self.counts.items()))
            else:
                self._start_countdown(now_s)
        return name

    def label_frame(self, frame, detection=None, layout=None):
        """:meth:`label` with the current monotonic time (the publisher's ``label_fn``); with
        ``detection`` and its ``layout``, a frame in which nobody was found is not counted."""
        usable = True
        if detection is not None and layout is not None:
            h_key, present = layout.pack(detection.landmarks)
            usable = not layout.frame_problems(h_key, present)
        return self.label(time.monotonic(), usable)

    def _start_countdown(self, now_s):
        self._state = COUNTDOWN
        self._countdown_end_s = now_s + self.countdown_s
        self._log('get ready for %s (%d/%d): recording starts in %.1f s'
                  % (self.current_class, self._index + 1, len(self.classes), self.countdown_s))

    @property
    def current_class(self):
        return self.classes[self._index] if self._index < len(self.classes) else ''

    def progress(self):
        """The current :class:`Progress`."""
        remaining_s = 0.0
        if self._state == COUNTDOWN and self._countdown_end_s is not None and self._now_s is not None:
            remaining_s = max(0.0, self._countdown_end_s - self._now_s)
        elif self._state == COUNTDOWN:
            remaining_s = self.countdown_s
        return Progress(self._state, self._index, self.current_class, self._samples,
                        self.samples_per_class, len(self.classes), remaining_s)

    def status_lines(self):
        """Lines of text for the annotated image."""
        p = self.progress()
        if p.state == DONE:
            return ['recording done: %s' % ', '.join('%s %d' % kv for kv in self.counts.items())]
        head = 'class %d/%d: %s' % (p.class_index + 1, p.n_classes, p.class_name)
        if p.state == COUNTDOWN:
            return [head, 'get ready: %.1f s' % p.remaining_s]
        return [head, 'recording %d/%d' % (p.samples, p.samples_per_class)]


def schedule_from_params(lookup: Callable[[str], Any],
                         log: Optional[Callable[[str], None]] = None) -> Optional['RecordingSchedule']:
    """The schedule the :data:`SCHEDULE_PARAMETERS` (``classes``, ``samples_per_class``,
    ``countdown``) ask for.

    Args:
        lookup: callable name -> value or MISSING.
        log: passed to :class:`RecordingSchedule`.

    Returns:
        a :class:`RecordingSchedule`, or None when ``classes`` is unset or empty (the
        publisher then labels every frame with its ``name`` parameter, as before).

    Raises:
        ParameterError: naming the bad parameter.
    """
    v = SCHEDULE_PARAMETERS.read(lookup)
    if v.classes in ('', None, []):
        return None
    return RecordingSchedule(parse_classes(v.classes), v.samples_per_class, v.countdown, log=log)


Span = collections.namedtuple('Span', ['start_s', 'end_s', 'label'])


class LabelsError(ValueError):
    """A labels file cannot be used. The message names the file and line."""


class SpanLabels:
    """Time spans with a class each; :meth:`label_at` gives the class of a time.

    A span holds times ``start_s <= t < end_s``. Spans may not overlap.

    Args:
        spans: :class:`Span` tuples (any order).

    Raises:
        LabelsError: for an empty span, overlapping spans or an empty class.
    """

    def __init__(self, spans, origin='labels'):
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
    def from_csv(cls, path):
        """Reads ``start_s,end_s,class`` rows; a first row naming those columns is a header.

        The file is UTF-8 (a byte-order mark is dropped); class names follow the rules
        of :func:`parse_classes`.

        Raises:
            LabelsError: naming the file and line of a bad row, or of the first byte
                that is not UTF-8; OSError if unreadable.
        """
        spans = []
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
    def classes(self):
        """The class names in order of first appearance in time."""
        return tuple(collections.OrderedDict((s.label, None) for s in self.spans))

    @property
    def end_s(self):
        """The end of the last span."""
        return self.spans[-1].end_s

    def label_at(self, t_s):
        """The class of the span holding ``t_s``, or '' outside every span."""
        i = bisect.bisect_right(self._starts, t_s) - 1
        if i >= 0 and t_s < self.spans[i].end_s:
            return self.spans[i].label
        return ''

    def hold_back(self, fraction):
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
        kept, held = [], []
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

    def to_csv_text(self):
        """The spans as a LABELS.csv (``start_s,end_s,class`` header and rows), readable by :meth:`from_csv`."""
        return ''.join(['start_s,end_s,class\n'] + ['%r,%r,%s\n' % (s.start_s, s.end_s, s.label) for s in self.spans])


#: What ``rosbag record -o PREFIX`` adds to the prefix: ``_YYYY-MM-DD-HH-MM-SS.bag``
#: (and ``.active`` while recording); the checked name has the same length.
BAG_SUFFIX_EXAMPLE = '_2000-01-01-00-00-00.bag.active'


def bag_prefix(data_dir, project, allow_outside=False):
    """The checked ``rosbag record -o`` prefix of a session's bag: ``<data_dir>/<project>``.

    The bag is user data like the CSV, so its name goes through the same checks before
    the recorder starts: a plain project name (no ``/``: ``../x`` would put the bag
    beside the data directory), a data directory that is (or can become) a folder, a
    bag name the file system can hold, write permission.

    Args:
        data_dir: the data directory (``~`` and variables are expanded).
        project: the project name.
        allow_outside: passed to :func:`sk_tracking.core.paths.writable_path`.

    Returns:
        str: the prefix, in the symlink-resolved data directory.

    Raises:
        DatasetError: naming the project or the path.
    """
    name = check_project_name(project)
    try:
        path = paths.writable_path(name + BAG_SUFFIX_EXAMPLE, expand_data_dir(data_dir), allow_outside,
                                   what='bag')
    except paths.PathError as exc:
        raise DatasetError(str(exc)) from None
    return os.path.join(os.path.dirname(path), name)


def ask_interactively(ask=input, say=print):
    """The original project's prompts: project name, how many positions, each name.

    Only for a person at a terminal (``record --interactive``); never under a launch file.

    Args:
        ask: prompt function returning the typed answer.
        say: output function for retries.

    Returns:
        (project, classes).
    """
    project = ''
    while not project:
        project = ask('What is your project name ? ').strip()
    while True:
        answer = ask('How many positions do you want to set up ? ').strip()
        try:
            count = parse_count(answer, 'positions')
            break
        except ParameterError:
            say('Please write a whole number of at least 1')
    classes = []
    while len(classes) < count:
        name = ask('Name of position %d ? ' % (len(classes) + 1)).strip()
        try:
            parse_classes(classes + [name])
        except ParameterError as exc:
            say(str(exc).replace('parameter classes', 'position names'))
            continue
        classes.append(name)
    return project, tuple(classes)
