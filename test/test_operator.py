"""The claim/release state machine (sk_tracking.people.arbiter) on synthetic pose arrays."""

import math

import numpy as np
import pytest

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.people.arbiter import (GESTURES, OperatorArbiter, OperatorError, both_hands_up, one_hand_up,
                                  operator_config)
from sk_tracking.perception.landmarks import Pose


def pose(left_up=False, right_up=False, visibility=1.0):
    """A standing person: nose at y 0.3, wrists at 0.7, or at 0.1 when raised."""
    arr = np.zeros((33, 4))
    arr[:, 0], arr[:, 1], arr[:, 3] = 0.5, 0.5, visibility
    arr[Pose.NOSE, 1] = 0.3
    arr[Pose.LEFT_WRIST, 1] = 0.1 if left_up else 0.7
    arr[Pose.RIGHT_WRIST, 1] = 0.1 if right_up else 0.7
    return arr


UP, DOWN, WAVE = pose(True, True), pose(), pose(left_up=True)


def run(arbiter, frames, ids=('a', 'b'), t0=0.0, dt=0.1):
    """frames: list of dict id -> pose or None (None: not observed); every id in view."""
    events, t = [], t0
    for frame in frames:
        for track_id, p in frame.items():
            e = arbiter.observe(track_id, p, t)
            if e:
                events.append(e)
        e = arbiter.update([i for i in ids if i in frame or i in ids], t)
        if e:
            events.append(e)
        t += dt
    return events, t


def test_gesture_rules():
    assert both_hands_up(UP) and not both_hands_up(WAVE) and not both_hands_up(DOWN)
    assert one_hand_up(WAVE) and not one_hand_up(UP) and not one_hand_up(DOWN)
    assert not both_hands_up(pose(True, True, visibility=0.2)), 'unseen wrists are not raised'
    assert not GESTURES['none'](UP)


def test_claim_needs_the_gesture_held_for_claim_duration():
    arb = OperatorArbiter(claim_duration_s=1.0)
    events, _ = run(arb, [{'a': UP}] * 10)  # 0.0 .. 0.9 s
    assert arb.operator_id is None and not events
    events, _ = run(arb, [{'a': UP}], t0=1.0)
    assert arb.operator_id == 'a' and events[0].kind == 'claimed'


def test_claim_restarts_when_the_gesture_breaks():
    arb = OperatorArbiter(claim_duration_s=1.0)
    run(arb, [{'a': UP}] * 8 + [{'a': DOWN}] + [{'a': UP}] * 8)
    assert arb.operator_id is None


def test_claim_restarts_after_a_gap_without_observations():
    arb = OperatorArbiter(claim_duration_s=1.0, max_gap_s=0.5)
    arb.observe('a', UP, 0.0)
    arb.observe('a', UP, 0.9)  # 0.9 s after the last observation: a new hold
    assert arb.observe('a', UP, 1.2) is None and arb.operator_id is None


def test_bystander_cannot_take_over_while_an_operator_holds_control():
    arb = OperatorArbiter(claim_duration_s=0.5, lost_timeout_s=1.0)
    run(arb, [{'a': UP}] * 6)
    assert arb.operator_id == 'a'
    events, _ = run(arb, [{'a': DOWN, 'b': UP}] * 50, t0=1.0)
    assert arb.operator_id == 'a' and not events
    # Nor can they release the operator's control with the release gesture.
    events, _ = run(arb, [{'b': WAVE}] * 50, t0=6.0)
    assert arb.operator_id == 'a' and not events


def test_release_gesture_releases():
    arb = OperatorArbiter(claim_duration_s=0.5, release_duration_s=0.5)
    run(arb, [{'a': UP}] * 6)
    events, _ = run(arb, [{'a': WAVE}] * 6, t0=1.0)
    assert arb.operator_id is None
    assert [(e.kind, e.track_id, e.reason) for e in events] == [('released', 'a', 'gesture')]


def test_a_short_release_gesture_does_not_release():
    arb = OperatorArbiter(claim_duration_s=0.5, release_duration_s=1.0)
    run(arb, [{'a': UP}] * 6)
    run(arb, [{'a': WAVE}] * 5 + [{'a': DOWN}] + [{'a': WAVE}] * 5, t0=1.0)
    assert arb.operator_id == 'a'


def test_operator_out_of_view_for_lost_timeout_releases():
    arb = OperatorArbiter(claim_duration_s=0.5, lost_timeout_s=2.0)
    run(arb, [{'a': UP}] * 6)
    assert arb.update(['b'], 1.0) is None
    # Last seen at 0.5 s (the claiming frame): lost from 2.5 s on.
    assert arb.update(['b'], 2.45) is None and arb.operator_id == 'a'
    event = arb.update(['b'], 2.6)
    assert event.kind == 'released' and event.reason == 'lost' and arb.operator_id is None


def test_operator_back_in_view_within_lost_timeout_keeps_control():
    arb = OperatorArbiter(claim_duration_s=0.5, lost_timeout_s=2.0)
    run(arb, [{'a': UP}] * 6)
    arb.update([], 1.0)
    arb.update(['a'], 2.5)
    assert arb.update([], 4.0) is None and arb.operator_id == 'a'


def test_bystander_can_claim_after_the_operator_released():
    arb = OperatorArbiter(claim_duration_s=0.5, lost_timeout_s=1.0)
    run(arb, [{'a': UP}] * 6)
    arb.update(['b'], 1.0)
    arb.update(['b'], 2.0)
    assert arb.operator_id is None
    run(arb, [{'b': UP}] * 7, ids=('b',), t0=2.1)
    assert arb.operator_id == 'b'


def test_claim_in_progress_is_lost_when_the_person_leaves():
    arb = OperatorArbiter(claim_duration_s=1.0)
    for i in range(8):
        arb.observe('a', UP, i * 0.1)
    arb.update([], 0.8, tracked_ids=[])
    assert arb.claim_progress('a', 0.8) == 0.0


@pytest.mark.parametrize('kwargs, name', [
    (dict(claim_duration_s=float('nan')), 'claim_duration_s'),
    (dict(lost_timeout_s=0), 'lost_timeout_s'),
    (dict(release_duration_s=-1), 'release_duration_s'),
    (dict(claim_gesture='wave_wildly'), 'claim_gesture'),
    (dict(claim_gesture='one_hand_up', release_gesture='one_hand_up'), 'release_gesture'),
])
def test_bad_arbiter_settings_name_themselves(kwargs, name):
    with pytest.raises(OperatorError, match=name):
        OperatorArbiter(**kwargs)


def lookup_of(**values):
    return lambda name: values.get(name, MISSING)


def test_operator_config_defaults():
    config = operator_config(lookup_of())
    assert (config.claim_gesture, config.claim_duration_s, config.lost_timeout_s, config.max_people) == \
        ('both_hands_up', 1.0, 2.0, 3)


@pytest.mark.parametrize('values, name', [
    (dict(max_people=0), 'max_people'),
    (dict(max_people=-2), 'max_people'),
    (dict(max_people=1.5), 'max_people'),
    (dict(claim_duration_s=float('nan')), 'claim_duration_s'),
    (dict(claim_duration_s='nan'), 'claim_duration_s'),
    (dict(claim_duration_s=0), 'claim_duration_s'),
    (dict(lost_timeout_s=math.inf), 'lost_timeout_s'),
    (dict(claim_gesture='nod'), 'claim_gesture'),
    (dict(release_gesture='both_hands_up'), 'release_gesture'),
    (dict(min_face_confidence=2), 'min_face_confidence'),
])
def test_bad_operator_parameters_name_themselves(values, name):
    with pytest.raises(ParameterError, match=name):
        operator_config(lookup_of(**values))


def write(tmp_path, text):
    path = tmp_path / 'actions.yaml'
    path.write_text(text)
    return str(path)


MAP = 'mapping:\n  GO: {action: GO, min_probability: 0.7}\n'


def test_the_action_map_names_the_gestures_and_the_detector_still_reads_it(tmp_path):
    from sk_tracking.core.actions import ActionMap
    path = write(tmp_path, MAP + 'operator:\n  claim: right_hand_up\n  release: left_hand_up\n')
    config = operator_config(lookup_of(actions=path))
    assert (config.claim_gesture, config.release_gesture) == ('right_hand_up', 'left_hand_up')
    assert list(ActionMap.from_yaml(path).classes) == ['GO']


def test_parameters_win_over_the_action_map_and_empty_ones_do_not(tmp_path):
    path = write(tmp_path, MAP + 'operator:\n  claim: right_hand_up\n')
    config = operator_config(lookup_of(actions=path, claim_gesture='left_hand_up', release_gesture=''))
    assert (config.claim_gesture, config.release_gesture) == ('left_hand_up', 'one_hand_up')
    assert operator_config(lookup_of(actions=write(tmp_path, MAP))).claim_gesture == 'both_hands_up'


@pytest.mark.parametrize('block, text', [
    ('operator:\n  claim: nod\n', 'operator.claim'),
    ('operator:\n  grab: both_hands_up\n', 'unknown key grab'),
    ('operator: both_hands_up\n', '"operator" must be a dict'),
])
def test_bad_operator_block_names_the_file_and_key(tmp_path, block, text):
    path = write(tmp_path, MAP + block)
    with pytest.raises(ParameterError, match='actions') as err:
        operator_config(lookup_of(actions=path))
    assert path in str(err.value) and text in str(err.value)


def test_missing_action_map_is_a_parameter_error(tmp_path):
    with pytest.raises(ParameterError, match='actions'):
        operator_config(lookup_of(actions=str(tmp_path / 'nope.yaml')))
