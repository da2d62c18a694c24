"""Per-frame accuracy of a hand rule set on a labelled real video.

A small stand-in for ``python -m sk_tracking evaluate VIDEO --labels LABELS.csv --rules
NAME`` (built on another branch): :func:`detections` runs MediaPipe once per video and
process (``functools.lru_cache``), :func:`score` compares a rule set's per-frame gesture
with the labels. Swap :func:`score` for the command once it exists.

Scoring: only frames inside a labelled span *and with a hand* count. The expected answer
is the span's class when the rule set can name it, else ``NO_GESTURE`` (the angle rules
have no pinky-only gesture: on a raised pinky they are right to say none).
"""

import collections
import functools
import os

from sk_tracking.data.span_labels import SpanLabels
from sk_tracking.rules.hand import NO_GESTURE, select_hand

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LABELS_DIR = os.path.join(ROOT, 'test', 'data', 'labels')

#: The ASL video of ../shared/media and its labels (test/data/labels).
ASL_VIDEO = 'video/asl_hand_13s__tfjs.mp4'
ASL_LABELS = os.path.join(LABELS_DIR, 'asl_hand_13s.csv')

Score = collections.namedtuple('Score', ['right', 'total'])


@functools.lru_cache(maxsize=None)
def detections(path, solution='hands'):
    """MediaPipe on every frame of a video, in video mode (tracking), as ``record`` runs it.

    Returns:
        tuple of (source_time_s, Detection), one per frame.
    """
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    from sk_tracking.perception.source_registry import open_source
    out = []
    with open_source(path) as source, LandmarkDetector(solution, ('right_hand', 'left_hand'),
                                                       static_image_mode=False) as detector:
        for frame in source:
            out.append((frame.source_time_s, detector.process(frame.image)))
    return tuple(out)


def labelled_hands(frames, labels_path):
    """(frame index, label, hand, width, height) of the labelled frames with a hand."""
    spans = SpanLabels.from_csv(labels_path)
    out = []
    for index, (t_s, detection) in enumerate(frames):
        label = spans.label_at(t_s)
        if not label:
            continue
        _, hand = select_hand(detection.landmarks, 'any')
        if hand is not None:
            out.append((index, label, hand, detection.width, detection.height))
    return out


def score(frames, labels_path, rules, gestures):
    """Per-class counts of the frames a rule set gets right.

    Args:
        frames: :func:`detections` of the video.
        labels_path: its ``start_s,end_s,class`` CSV.
        rules: an object with ``classify(hand, width, height) -> HandGesture``.
        gestures: the names the rule set can return (e.g. ``ANGLE_GESTURES``).

    Returns:
        (dict class -> Score, list of (frame index, label, expected, got) of the misses).
    """
    counts = collections.defaultdict(lambda: [0, 0])
    misses = []
    for index, label, hand, width, height in labelled_hands(frames, labels_path):
        expected = label if label in gestures else NO_GESTURE
        got = rules.classify(hand, width, height).gesture
        counts[label][1] += 1
        if got == expected:
            counts[label][0] += 1
        else:
            misses.append((index, label, expected, got))
    return {label: Score(*c) for label, c in sorted(counts.items())}, misses


def overall(scores):
    """Score over every class of a :func:`score` result."""
    return Score(sum(s.right for s in scores.values()), sum(s.total for s in scores.values()))


def describe(scores):
    """One line: overall and per-class right/total with percentages."""
    def pct(s):
        return '%d/%d (%.1f %%)' % (s.right, s.total, 100.0 * s.right / max(1, s.total))
    return 'all %s; %s' % (pct(overall(scores)),
                           ', '.join('%s %s' % (label, pct(s)) for label, s in scores.items()))
