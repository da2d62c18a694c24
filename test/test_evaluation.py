"""learning/evaluation: frames labelled from spans, scored per class, nobody counted apart."""

import numpy as np
import pytest

from sk_tracking.data.span_labels import Span, SpanLabels
from sk_tracking.learning import evaluation
from sk_tracking.learning.evaluation import NOTHING, FrameInput, Observation
from sk_tracking.perception.layout import Layout
from sk_tracking.rules.frame_rules import FRAME_RULES

POSE = Layout(('pose',))


class ScriptedJudge:
    """Answers (found, problem) from a dict frame index -> answer, via the landmarks' 'i'."""

    def __init__(self, answers):
        self.answers = answers
        self.asked = []

    def classify(self, landmarks, width, height):
        self.asked.append(landmarks['i'])
        return self.answers[landmarks['i']]


def frames(n, fps=10.0):
    return [FrameInput(i, i / fps, lambda i=i: Observation(POSE, {'i': i}, 64, 48, None)) for i in range(n)]


SPANS = SpanLabels([Span(0.0, 0.4, 'GO'), Span(0.5, 0.9, 'STOP'), Span(0.9, 1.2, NOTHING)])
# frames at 0.0 .. 1.3 s (10 fps): 0-3 GO, 4 unlabelled, 5-8 STOP, 9-11 nothing, 12+ past the end
ANSWERS = {0: ('GO', ''), 1: ('GO', ''), 2: ('STOP', ''), 3: ('', 'nobody found'),
           5: ('STOP', ''), 6: ('', ''), 7: ('', 'missing pose'), 8: ('LEFT', ''),
           9: ('', ''), 10: ('GO', ''), 11: ('', '')}


def scored():
    judge = ScriptedJudge(ANSWERS)
    misread = []
    result = evaluation.evaluate_frames(frames(14), SPANS, judge, on_misread=lambda o, seen: misread.append(o.index))
    return result, judge, misread


def test_counts_per_class_with_nobody_apart():
    summary = scored()[0].summary()
    assert summary['classes'] == {
        'GO': {'labelled': 4, 'nobody': 1, 'scored': 3, 'right': 2, 'wrong': 1, 'accuracy': 0.6667},
        'STOP': {'labelled': 4, 'nobody': 1, 'scored': 3, 'right': 1, 'wrong': 2, 'accuracy': 0.3333},
        NOTHING: {'labelled': 3, 'nobody': 0, 'scored': 3, 'right': 2, 'wrong': 1, 'accuracy': 0.6667},
    }
    assert (summary['labelled'], summary['nobody'], summary['scored'], summary['right'], summary['wrong']) == \
        (11, 2, 9, 5, 4)
    assert summary['accuracy'] == pytest.approx(5 / 9, abs=1e-4)
    assert summary['nobody_reasons'] == {'missing pose': 1, 'nobody found': 1}


def test_confusion_rows_expected_columns_found_with_a_nothing_column():
    conf = scored()[0].summary()['confusion']
    assert conf['rows'] == ['GO', 'STOP', NOTHING]
    assert conf['columns'] == ['GO', 'STOP', 'LEFT', NOTHING]
    assert conf['counts'] == [[2, 1, 0, 0],
                              [0, 1, 1, 1],
                              [1, 0, 0, 2]]
    # nobody frames are in no cell
    assert sum(map(sum, conf['counts'])) == 9


def test_unlabelled_frames_are_never_judged_and_reading_stops_at_the_last_span():
    result, judge, _ = scored()
    assert judge.asked == [0, 1, 2, 3, 5, 6, 7, 8, 9, 10, 11]
    summary = result.summary()
    assert summary['frames_read'] == 12 and summary['unlabelled'] == 1


def test_misread_frames_are_the_wrong_ones_with_a_person():
    result, _, misread = scored()
    assert misread == [2, 6, 8, 10]
    assert [(m['frame'], m['expected'], m['found']) for m in result.summary()['misread']] == [
        (2, 'GO', 'STOP'), (6, 'STOP', NOTHING), (8, 'STOP', 'LEFT'), (10, NOTHING, 'GO')]


def test_report_prints_the_table_the_nobody_line_and_the_matrix():
    text = evaluation.format_report(scored()[0].summary())
    lines = text.splitlines()
    assert lines[0].split() == ['class', 'labelled', 'nobody', 'right', 'wrong', 'accuracy']
    assert lines[1].split() == ['GO', '4', '1', '2', '1', '0.667']
    assert lines[4].split() == ['overall', '11', '2', '5', '4', '0.556']
    assert 'nobody found in 2 labelled frames, not scored (missing pose 1, nobody found 1)' in text
    assert ['expected', 'GO', 'STOP', 'LEFT', NOTHING] in [line.split() for line in lines]
    assert lines[-1].split() == [NOTHING, '1', '0', '0', '2']


def test_nothing_scored_gives_no_accuracy():
    result = evaluation.evaluate_frames(frames(3), SpanLabels([Span(0, 1, 'GO')]),
                                        ScriptedJudge({i: ('', 'nobody found') for i in range(3)}))
    summary = result.summary()
    assert summary['accuracy'] is None and summary['nobody'] == 3
    assert summary['classes']['GO']['accuracy'] is None
    assert 'accuracy - on 0 labelled frames' in evaluation.format_report(summary)


def test_malformed_observation_counts_with_the_nobody_frames():
    bad = [FrameInput(0, 0.0, lambda: Observation(None, {}, 0, 0, None, 'malformed: short H_Key'))]
    summary = evaluation.evaluate_frames(bad, SpanLabels([Span(0, 1, 'GO')]), ScriptedJudge({})).summary()
    assert summary['nobody_reasons'] == {'malformed: short H_Key': 1} and summary['scored'] == 0


def test_frame_rules_say_nobody_for_a_missing_or_degenerate_part():
    arm = FRAME_RULES['arm']
    assert arm.classify({'pose': None}, 640, 480) == ('', 'missing pose')
    assert arm.classify({'pose': np.full((33, 4), 0.5)}, 640, 480) == ('', 'degenerate pose')
    hand = FRAME_RULES['hand']
    assert hand.classify({'right_hand': None, 'left_hand': None}, 640, 480) == ('', 'nobody found')
