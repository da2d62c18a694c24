"""The class-by-class recording schedule: which class a live frame is labelled with.

:class:`RecordingSchedule` labels live frames class by class without a keyboard: a
countdown, then ``samples_per_class`` labelled frames, then the next class's countdown,
until every class is done. It is a plain state machine driven by the time passed in (no
threads, no ROS), so the publisher node, the ``record`` command and the tests drive it
alike. Its numbers are declared once in :data:`SCHEDULE_PARAMETERS`.

This module never imports rospy.
"""

import collections
import time
from typing import Any, Callable, List, Optional, Sequence, Tuple, Union

from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.core.params import ParameterError
from sk_tracking.data.class_names import CLASS_NAME_RULE, class_name_problem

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


def parse_classes(value: Any, name: str = 'classes') -> Tuple[str, ...]:
    """Reads a list of class names: a comma-separated string or a sequence.

    Raises:
        ParameterError: naming ``name`` for an empty list, a repeated name, or a name
            :func:`sk_tracking.data.class_names.class_name_problem` refuses (the one check of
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

    def __init__(self, classes: Union[str, Sequence[str]], samples_per_class: int, countdown_s: float,
                 log: Optional[Callable[[str], None]] = None):
        self.classes = parse_classes(classes)
        given = {'samples_per_class': samples_per_class, 'countdown': countdown_s}
        numbers = SCHEDULE_PARAMETERS.read(lambda name: given[name], names=given)
        self.samples_per_class, self.countdown_s = numbers.samples_per_class, numbers.countdown
        self._log = log or (lambda text: None)
        self._index = 0
        self._samples = 0
        self._countdown_end_s: Optional[float] = None  # set by the first frame's time
        self._state = COUNTDOWN
        self._now_s: Optional[float] = None
        self.counts = collections.OrderedDict((c, 0) for c in self.classes)

    @property
    def done(self) -> bool:
        """True once every class has its samples."""
        return self._state == DONE

    def recording_at(self, now_s: float) -> bool:
        """True when a frame at ``now_s`` would be labelled (not counting down, not done)."""
        if self._state == DONE:
            return False
        if self._countdown_end_s is None or self._state == COUNTDOWN:
            return self._countdown_end_s is not None and now_s >= self._countdown_end_s
        return True

    def label(self, now_s: float, usable: bool = True) -> str:
        """The class for a frame at ``now_s`` (seconds, monotonic), advancing the schedule.

        Args:
            now_s: the frame's time.
            usable: False when nobody was found in the frame: it gets no label and is not
                counted (the countdown still advances).
        """
        self._now_s = now_s
        if self._state == DONE:
            return ''
        end_s = self._countdown_end_s
        if end_s is None:
            end_s = self._start_countdown(now_s)
        if self._state == COUNTDOWN:
            if now_s < end_s:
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

    def label_frame(self, frame: Any, detection: Any = None, layout: Any = None) -> str:
        """:meth:`label` with the current monotonic time (the publisher's ``label_fn``); with
        ``detection`` and its ``layout``, a frame in which nobody was found is not counted."""
        usable = True
        if detection is not None and layout is not None:
            h_key, present = layout.pack(detection.landmarks)
            usable = not layout.frame_problems(h_key, present)
        return self.label(time.monotonic(), usable)

    def _start_countdown(self, now_s: float) -> float:
        """Starts the current class's countdown at ``now_s`` and returns its end."""
        self._state = COUNTDOWN
        self._countdown_end_s = end_s = now_s + self.countdown_s
        self._log('get ready for %s (%d/%d): recording starts in %.1f s'
                  % (self.current_class, self._index + 1, len(self.classes), self.countdown_s))
        return end_s

    @property
    def current_class(self) -> str:
        return self.classes[self._index] if self._index < len(self.classes) else ''

    def progress(self) -> Progress:
        """The current :class:`Progress`."""
        remaining_s = 0.0
        if self._state == COUNTDOWN and self._countdown_end_s is not None and self._now_s is not None:
            remaining_s = max(0.0, self._countdown_end_s - self._now_s)
        elif self._state == COUNTDOWN:
            remaining_s = self.countdown_s
        return Progress(self._state, self._index, self.current_class, self._samples,
                        self.samples_per_class, len(self.classes), remaining_s)

    def status_lines(self) -> List[str]:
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
