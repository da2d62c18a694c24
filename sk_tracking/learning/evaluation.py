"""Judging a model or a rule set on labelled frames: per-frame accuracy, confusion, misreads.

The way to check a model or a rule set on a new person before it drives a robot
(``python -m sk_tracking evaluate``). The pieces:

- a frame stream: :class:`FrameInput` items (index, time in seconds from the source's
  start, and ``observe()``, which runs MediaPipe or decodes a message only when asked):
  :func:`media_frames` for videos and image folders, the command's bag reader for bags;
- a judge: anything with ``classify(landmarks, width, height) -> (found, problem)``: a
  rule set of ``sk_tracking.rules.frame_rules`` or a :class:`ModelJudge`; ``found`` is
  the frame's class ('' for none), ``problem`` why nobody is there ('' when someone is);
- :func:`evaluate_frames`: labels every frame from a ``SpanLabels`` (the LABELS.csv of
  ``record``), judges the labelled ones, and fills an :class:`Evaluation`;
- :class:`Evaluation`: counts per class, the confusion matrix (rows expected, columns
  found, with a :data:`NOTHING` column for frames where a person was seen but no class
  given) and the frames in which nobody was found, which are counted apart: they are
  neither right nor wrong (DESIGN.md: "nobody" is never a class, and a robot stops then);
- the contact sheet of misread frames is :mod:`sk_tracking.learning.contact_sheet`.

A labels span whose class is :data:`NOTHING` says that no class is expected there (a
person standing idle); a frame there is right when the judge finds nothing.

This module never imports rospy.
"""

import collections
from typing import Any, Callable, Counter, Dict, Iterable, Iterator, List, Mapping, Optional, Sequence, Tuple

from sk_tracking.learning.detector import Detector
from sk_tracking.learning.detector_parameters import DEFAULT_THRESHOLD

#: The confusion matrix's column (and a labels class) for "a person, but no class".
NOTHING = 'nothing'

FrameInput = collections.namedtuple('FrameInput', ['index', 'time_s', 'observe'])
FrameInput.__doc__ = """One frame of a source, not yet looked at.

Attributes:
    index: 0-based frame (or message) number.
    time_s: seconds from the source's start (video: index / fps; folder: index / the
        folder's frame rate; bag: message time minus the first message's).
    observe: callable returning the frame's :class:`Observation` (runs MediaPipe, or
        decodes a message): called only for labelled frames.
"""

Observation = collections.namedtuple('Observation', ['layout', 'landmarks', 'width', 'height', 'image', 'problem'],
                                     defaults=('',))
Observation.__doc__ = """What was found in one frame.

Attributes:
    layout: the frame's ``Layout``.
    landmarks: dict part -> (n, 4) array, None for a part not found.
    width, height: image size in pixels.
    image: the BGR image, or None (a bag of landmark messages holds no pixels).
    problem: why the frame cannot be judged at all (a malformed message), '' normally:
        such a frame is counted with the nobody frames, under this reason.
"""

Outcome = collections.namedtuple('Outcome', ['index', 'time_s', 'expected', 'found', 'problem'])
Outcome.__doc__ = """How one labelled frame was judged.

Attributes:
    index, time_s: the frame's.
    expected: its class from the labels.
    found: the judge's class, '' for none.
    problem: why nobody was found ('' when a person was): such a frame is counted apart.
"""


def is_right(expected: str, found: str) -> bool:
    """Whether a frame found as ``found`` ('' for none) is right for the label ``expected``."""
    return found == expected or (expected == NOTHING and found == '')


class Evaluation:
    """Counts of labelled frames, per class and in a confusion matrix.

    Args:
        classes: the labels' classes, in the order the tables list them.
    """

    def __init__(self, classes: Sequence[str] = ()):
        self.classes = list(classes)
        self.outcomes: List[Outcome] = []
        self.frames_read = 0
        self.unlabelled = 0

    def add(self, index: int, time_s: float, expected: str, found: str, problem: str = '') -> Outcome:
        """Records one labelled frame and returns its :class:`Outcome`."""
        if expected not in self.classes:
            self.classes.append(expected)
        outcome = Outcome(int(index), float(time_s), str(expected), str(found or ''), str(problem or ''))
        self.outcomes.append(outcome)
        return outcome

    @staticmethod
    def misread(outcome: Outcome) -> bool:
        """True for a frame with a person whose class is wrong (nobody frames are not misreads)."""
        return not outcome.problem and not is_right(outcome.expected, outcome.found)

    @property
    def labelled(self) -> int:
        return len(self.outcomes)

    def columns(self) -> List[str]:
        """The confusion matrix's columns: the expected classes, then other classes found, then nothing."""
        found = [o.found for o in self.outcomes if not o.problem and o.found]
        extra = sorted(set(found) - set(self.classes) - {NOTHING})
        return [c for c in self.classes if c != NOTHING] + extra + [NOTHING]

    def summary(self) -> Dict[str, Any]:
        """The figures as a JSON-able dict.

        Returns:
            dict with ``frames_read`` (frames the source gave up to the labels' end),
            ``unlabelled`` (of those, outside every span), ``labelled``, ``nobody``
            (labelled frames in which nobody was found: not scored), ``scored``
            (labelled minus nobody), ``right``, ``wrong``, ``accuracy`` (right / scored,
            None when nothing was scored), ``nobody_reasons`` (reason -> frames),
            ``classes`` (class -> labelled, nobody, scored, right, wrong, accuracy),
            ``confusion`` (``rows``: expected classes, ``columns``: found, ``counts``:
            one list per row; nobody frames are not in it) and ``misread`` (frame,
            time_s, expected, found of every wrong frame).
        """
        columns = self.columns()
        col = {c: i for i, c in enumerate(columns)}
        counts = {c: [0] * len(columns) for c in self.classes}
        per_class: Dict[str, Dict[str, Any]] = collections.OrderedDict(
            (c, {'labelled': 0, 'nobody': 0, 'scored': 0, 'right': 0, 'wrong': 0, 'accuracy': None})
            for c in self.classes)
        reasons: Counter[str] = collections.Counter()
        for o in self.outcomes:
            row = per_class[o.expected]
            row['labelled'] += 1
            if o.problem:
                row['nobody'] += 1
                reasons[o.problem] += 1
                continue
            row['scored'] += 1
            row['right' if is_right(o.expected, o.found) else 'wrong'] += 1
            counts[o.expected][col[o.found or NOTHING]] += 1
        for row in per_class.values():
            row['accuracy'] = round(row['right'] / row['scored'], 4) if row['scored'] else None
        right = sum(r['right'] for r in per_class.values())
        scored = sum(r['scored'] for r in per_class.values())
        return {
            'frames_read': self.frames_read,
            'unlabelled': self.unlabelled,
            'labelled': self.labelled,
            'nobody': sum(reasons.values()),
            'scored': scored,
            'right': right,
            'wrong': scored - right,
            'accuracy': round(right / scored, 4) if scored else None,
            'nobody_reasons': dict(sorted(reasons.items())),
            'classes': dict(per_class),
            'confusion': {'rows': list(self.classes), 'columns': columns,
                          'counts': [counts[c] for c in self.classes]},
            'misread': [{'frame': o.index, 'time_s': round(o.time_s, 4), 'expected': o.expected,
                         'found': o.found or NOTHING} for o in self.outcomes if self.misread(o)],
        }


def _fmt_accuracy(value: Optional[float]) -> str:
    return '-' if value is None else '%.3f' % value


def format_report(summary: Mapping[str, Any]) -> str:
    """The summary as the lines ``evaluate`` prints: the per-class table, the overall line,
    the nobody count and the confusion matrix (rows expected, columns found)."""
    names = list(summary['classes'])
    width = max([len(c) for c in names] + [len('overall'), 8])
    lines = ['%-*s  %8s  %6s  %6s  %6s  %8s' % (width, 'class', 'labelled', 'nobody', 'right', 'wrong', 'accuracy')]
    for name, row in summary['classes'].items():
        lines.append('%-*s  %8d  %6d  %6d  %6d  %8s' % (width, name, row['labelled'], row['nobody'], row['right'],
                                                       row['wrong'], _fmt_accuracy(row['accuracy'])))
    lines.append('%-*s  %8d  %6d  %6d  %6d  %8s' % (width, 'overall', summary['labelled'], summary['nobody'],
                                                   summary['right'], summary['wrong'],
                                                   _fmt_accuracy(summary['accuracy'])))
    lines.append('')
    lines.append('accuracy %s on %d labelled frames with a person (%d frames read, %d outside every span)'
                 % (_fmt_accuracy(summary['accuracy']), summary['scored'], summary['frames_read'],
                    summary['unlabelled']))
    if summary['nobody']:
        lines.append('nobody found in %d labelled frame%s, not scored (%s): the robot would stop there'
                     % (summary['nobody'], '' if summary['nobody'] == 1 else 's',
                        ', '.join('%s %d' % kv for kv in summary['nobody_reasons'].items())))
    else:
        lines.append('nobody found in 0 labelled frames')
    conf = summary['confusion']
    cells = [max(len(c), 4) for c in conf['columns']]
    lines.append('')
    lines.append('confusion (rows expected, columns found; nobody frames not counted):')
    lines.append('  %-*s  %s' % (width, 'expected', '  '.join('%*s' % (w, c) for w, c in zip(cells, conf['columns']))))
    for name, counts in zip(conf['rows'], conf['counts']):
        lines.append('  %-*s  %s' % (width, name, '  '.join('%*d' % (w, n) for w, n in zip(cells, counts))))
    return '\n'.join(lines)


def evaluate_frames(frames: Iterable[FrameInput], spans: Any, judge: Any, evaluation: Optional['Evaluation'] = None,
                    on_misread: Optional[Callable[[Outcome, Observation], Any]] = None) -> 'Evaluation':
    """Labels, judges and counts the frames of a source.

    Frames outside every span are counted as unlabelled and never looked at (no
    MediaPipe); reading stops at the end of the last span.

    Args:
        frames: iterable of :class:`FrameInput`, in time order.
        spans: a ``sk_tracking.data.span_labels.SpanLabels``.
        judge: anything with ``classify(landmarks, width, height) -> (found, problem)``.
        evaluation: the :class:`Evaluation` to fill (a new one when None).
        on_misread: optional callable ``(outcome, observation)`` for each misread frame
            (the contact sheet's tiles).

    Returns:
        the :class:`Evaluation`.
    """
    evaluation = evaluation if evaluation is not None else Evaluation(spans.classes)
    for frame in frames:
        if frame.time_s >= spans.end_s:
            break
        evaluation.frames_read += 1
        expected = spans.label_at(frame.time_s)
        if not expected:
            evaluation.unlabelled += 1
            continue
        seen = frame.observe()
        if seen.problem:
            found, problem = '', seen.problem
        else:
            found, problem = judge.classify(seen.landmarks, seen.width, seen.height)
        outcome = evaluation.add(frame.index, frame.time_s, expected, found, problem)
        if on_misread is not None and evaluation.misread(outcome):
            on_misread(outcome, seen)
    return evaluation


class ModelJudge:
    """A trained bundle asked one frame at a time, as the detector node asks it.

    Per frame, no smoothing: the model's top class when its probability reaches the
    threshold, else nothing; a frame without the parts the model needs, or in which
    nobody was found, is a nobody frame (``Layout.frame_problems``, the one check).

    Args:
        bundle: a loaded ``sk_tracking.learning.bundle.Bundle``.
        threshold: minimum probability in [0, 1] (the detector's default 0.7; 0 takes
            the top class always).

    Raises:
        ValueError: on a threshold outside [0, 1].
    """

    def __init__(self, bundle: Any, threshold: float = DEFAULT_THRESHOLD):
        self.bundle = bundle
        self.detector = Detector(bundle, default_threshold=threshold, smoothing_frames=1)
        self.parts = tuple(bundle.layout.parts)

    def classify(self, landmarks: Mapping[str, Any], width: int, height: int) -> Tuple[str, str]:
        """(found, problem) of one frame (see the class doc); width and height are unused."""
        present = {p: landmarks.get(p) for p in self.parts}
        problem = self.bundle.layout.frame_problem(present, self.detector.required_parts)
        if problem:
            return '', problem
        return self.detector.update(self.bundle.layout, present).name, ''


def media_frames(source: Iterable[Any], detector: Any, fps: Optional[float] = None) -> Iterator[FrameInput]:
    """The :class:`FrameInput` stream of a video or image folder.

    Args:
        source: an opened ``sk_tracking.perception.sources`` source.
        detector: an open ``LandmarkDetector`` (runs only on frames that are observed).
        fps: frames per second to time the frames by (an image folder's; None: the
            source's own, i.e. the video's frame index / fps).
    """
    for frame in source:
        time_s = frame.index / float(fps) if fps else frame.source_time_s

        def observe(image=frame.image):
            detection = detector.process(image)
            return Observation(detector.layout, detection.landmarks, detection.width, detection.height, image)
        yield FrameInput(frame.index, time_s, observe)
