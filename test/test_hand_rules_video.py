"""The hand rule sets frame by frame on a labelled real video (MediaPipe Hands, video mode).

../shared/media/video/asl_hand_13s__tfjs.mp4 is labelled span by span in
test/data/labels/asl_hand_13s.csv (the ``record --labels`` format). On its labelled frames
with a hand, each rule set must get at least 95 % right, overall and in every class.

Measured (232 labelled frames, a hand in each):

============  ======================================  ==========================
rules         2-D (main before issue #22)             3-D
============  ======================================  ==========================
hand          230/232: fist 172/172, one 30/32,       232/232
              pinky (expected none) 28/28
drone         232/232                                 232/232
============  ======================================  ==========================

The video's hand faces the camera, so both agree here; turned side-on, the 2-D angles
lose the fists (test_hand_rules_turned.py).
"""

import collections

import labelled_video
import media
import pytest

from sk_tracking.data.span_labels import SpanLabels
from sk_tracking.rules.hand import ANGLE_GESTURES, EXTENSION_GESTURES, AngleRules, ExtensionRules

RULES = {'hand': (AngleRules(), ANGLE_GESTURES), 'drone': (ExtensionRules(), EXTENSION_GESTURES)}

#: Share of labelled frames with a hand each rule set must get right, overall and per class.
MIN_ACCURACY = 0.95


pytestmark = pytest.mark.slow  # real media through MediaPipe over many frames: make test only, not make test-fast


def asl_frames():
    return labelled_video.detections(media.shared(labelled_video.ASL_VIDEO))


def test_labels_file_reads_as_record_reads_it():
    """The labels are spans ``record --labels`` accepts, named by the rule sets' gestures."""
    spans = SpanLabels.from_csv(labelled_video.ASL_LABELS)
    names = set(ANGLE_GESTURES) | set(EXTENSION_GESTURES)
    assert {span.label for span in spans.spans} <= names
    assert spans.spans[0].start_s >= 0.0 and spans.spans[-1].end_s <= 13.0


def test_every_labelled_frame_has_a_hand():
    frames = asl_frames()
    assert len(frames) == 325
    spans = SpanLabels.from_csv(labelled_video.ASL_LABELS)
    labelled = sum(bool(spans.label_at(t_s)) for t_s, _ in frames)
    counts = collections.Counter(label for _, label, _, _, _ in
                                 labelled_video.labelled_hands(frames, labelled_video.ASL_LABELS))
    assert sum(counts.values()) == labelled
    assert counts == {'fist': 172, 'one': 32, 'pinky': 28}


@pytest.mark.parametrize('rules', sorted(RULES))
def test_rules_get_the_labelled_frames_right(rules):
    rule_set, names = RULES[rules]
    scores, misses = labelled_video.score(asl_frames(), labelled_video.ASL_LABELS, rule_set, names)
    summary = '%s rules: %s; misses (frame, label, expected, got): %s' % (
        rules, labelled_video.describe(scores), misses[:20])
    total = labelled_video.overall(scores)
    assert total.right >= MIN_ACCURACY * total.total, summary
    for label, score in scores.items():
        assert score.right >= MIN_ACCURACY * score.total, summary
    assert set(scores) == {'fist', 'one', 'pinky'}
