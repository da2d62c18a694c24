"""The claim/release state machine (sk_tracking.people.arbiter) and the gestures
(sk_tracking.people.gestures) on synthetic pose arrays."""

import numpy as np
import pytest

from sk_tracking.people.arbiter import OperatorArbiter
from sk_tracking.people.gestures import GESTURES, OperatorError, both_hands_up, one_hand_up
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
