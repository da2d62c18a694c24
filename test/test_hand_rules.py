"""Unit tests of sk_tracking.hand_rules on real landmarks (rotated numerically) and on parameters."""

import numpy as np
import pytest

import hand_media
from sk_tracking.landmarks import Hand
from sk_tracking.hand_rules import (ANGLE_GESTURES, NO_GESTURE, AngleRules, ExtensionRules, HandRuleError,
                                    finger_angles, hand_frame, in_hand_frame, to_pixels, vector_angle_deg)


def real_hand(rel):
    detection = hand_media.detect(rel)
    hand = next(iter(hand_media.found_hands(detection).values()))
    return hand, detection.width, detection.height


def test_vector_angle_is_unsigned_degrees():
    assert vector_angle_deg(np.array([1.0, 0.0]), np.array([0.0, 2.0])) == pytest.approx(90.0)
    assert vector_angle_deg(np.array([1.0, 0.0]), np.array([-1.0, 0.0])) == pytest.approx(180.0)
    assert vector_angle_deg(np.array([1.0, 1.0]), np.array([2.0, 2.0])) == pytest.approx(0.0, abs=1e-4)
    assert vector_angle_deg(np.zeros(2), np.array([1.0, 0.0])) == 180.0


@pytest.mark.parametrize('rel', [hand_media.FIST, hand_media.INDEX_UP, hand_media.OPEN_PALMS])
@pytest.mark.parametrize('angle_deg', [-90, -30, 30, 75, 180])
def test_both_rule_sets_are_invariant_to_in_plane_rotation(rel, angle_deg):
    hand, w, h = real_hand(rel)
    turned = hand_media.rotate_landmarks(hand, angle_deg, w, h)
    np.testing.assert_allclose(finger_angles(turned, w, h), finger_angles(hand, w, h), atol=1e-6)
    np.testing.assert_allclose(in_hand_frame(turned, w, h), in_hand_frame(hand, w, h), atol=1e-9)
    for rules in (AngleRules(), ExtensionRules()):
        assert rules.classify(turned, w, h).gesture == rules.classify(hand, w, h).gesture


def test_image_y_rules_would_fail_on_a_turned_hand():
    """Why the hand frame: the report's raw 'tip above PIP' in image y breaks at 120 degrees."""
    hand, w, h = real_hand(hand_media.OPEN_PALMS)
    turned = hand_media.rotate_landmarks(hand, 120, w, h)
    tip_above_pip_image = turned[Hand.INDEX_FINGER_TIP, 1] < turned[Hand.INDEX_FINGER_PIP, 1]
    assert not tip_above_pip_image
    assert ExtensionRules().extended(turned, w, h)[1]


def test_hand_frame_side_axis_points_to_the_index_for_either_hand():
    detection = hand_media.detect(hand_media.OPEN_PALMS)
    for hand in hand_media.found_hands(detection).values():
        p = to_pixels(hand, detection.width, detection.height)
        _, up, side, palm_px = hand_frame(p)
        assert palm_px > 0
        assert abs(np.dot(up, side)) < 1e-9
        q = in_hand_frame(hand, detection.width, detection.height)
        assert q[Hand.INDEX_FINGER_MCP, 0] > q[Hand.PINKY_MCP, 0]
        assert q[Hand.MIDDLE_FINGER_MCP, 1] == pytest.approx(1.0)  # one palm length up


def test_thresholds_are_parameters():
    hand, w, h = real_hand(hand_media.INDEX_UP)
    angles = finger_angles(hand, w, h)
    assert AngleRules().classify(hand, w, h).gesture == 'one'
    # Straight threshold below the index angle: the index no longer counts as straight.
    assert AngleRules(straight_deg=angles[1] - 1.0).classify(hand, w, h).gesture == NO_GESTURE
    # Bent threshold above the curled fingers' smallest angle: they no longer count as bent.
    strict = AngleRules(bent_deg=min(angles[2:]) + 1.0, thumb_bent_deg=179.0)
    assert strict.classify(hand, w, h).gesture != 'one'


def test_one_needs_the_manual_minimum_thumb_angle():
    hand, w, h = real_hand(hand_media.INDEX_UP)
    thumb = finger_angles(hand, w, h)[0]
    assert AngleRules(one_thumb_min_deg=thumb + 1.0, thumb_bent_deg=179.0).classify(hand, w, h).gesture != 'one'


def test_angle_table_order_follows_the_manual():
    rules = AngleRules()
    assert rules.classify_angles([60, 10, 10, 10, 10]) == 'four'
    assert rules.classify_angles([10, 10, 10, 10, 10]) == 'five'
    assert rules.classify_angles([10, 10, 90, 90, 90]) == 'hand_heart'
    assert rules.classify_angles([60, 10, 90, 90, 90]) == 'one'
    assert rules.classify_angles([60, 90, 10, 10, 10]) == 'OK'
    assert rules.classify_angles([10, 10, 90, 90, 10]) == 'nico-nico-ni'
    assert rules.classify_angles([10, 90, 90, 90, 10]) == 'six'
    assert rules.classify_angles([60, 57, 10, 10, 10]) == NO_GESTURE  # index between thresholds
    assert set(ANGLE_GESTURES) == {'fist', 'one', 'two', 'three', 'four', 'five', 'six', 'OK',
                                   'hand_heart', 'nico-nico-ni'}


@pytest.mark.parametrize('kwargs', [dict(bent_deg=200), dict(straight_deg=-1), dict(straight_deg=70)])
def test_bad_thresholds_are_refused(kwargs):
    with pytest.raises(HandRuleError):
        AngleRules(**kwargs)


def test_bad_margin_and_bad_shape_are_refused():
    with pytest.raises(HandRuleError, match='finger_margin'):
        ExtensionRules(finger_margin=-0.1)
    with pytest.raises(HandRuleError, match='shape'):
        finger_angles(np.zeros((20, 4)))
    with pytest.raises(HandRuleError, match='degenerate'):
        ExtensionRules().classify(np.zeros((21, 4)))


def test_extension_margin_decides_a_half_curled_finger():
    """The index-up photo's pinky tip is just past its PIP; a zero margin calls it open."""
    hand, w, h = real_hand(hand_media.INDEX_UP)
    assert ExtensionRules().classify(hand, w, h).gesture == 'one'
    assert ExtensionRules(finger_margin=0.0).extended(hand, w, h)[4]
