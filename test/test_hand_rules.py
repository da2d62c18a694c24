"""Unit tests of sk_tracking.rules.hand on real landmarks (rotated numerically) and on parameters."""

import math

import hand_media
import numpy as np
import pytest

from sk_tracking.perception.landmarks import FINGERS, Hand
from sk_tracking.rules.hand import (ANGLE_GESTURES, FINGER_NAMES, NO_GESTURE, AngleRules, ExtensionRules,
                                    HandRuleError, finger_angles, hand_frame, in_hand_frame, to_pixels,
                                    to_points, vector_angle_deg)

# A non-square image, so the synthetic hands also check that angles are taken in pixels.
SYNTH_W, SYNTH_H = 640, 480


def real_hand(rel):
    detection = hand_media.detect(rel)
    hand = next(iter(hand_media.found_hands(detection).values()))
    return hand, detection.width, detection.height


def _turned(vector, angle_deg):
    theta = math.radians(angle_deg)
    c, s = math.cos(theta), math.sin(theta)
    return np.array([c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]])


def synthetic_hand(bends_deg, width=SYNTH_W, height=SYNTH_H):
    """(21, 4) normalised landmarks of an upright hand whose fingers bend by exactly ``bends_deg``.

    Each finger leaves the wrist along its own direction; its distal part (the thumb
    from the MCP on, a long finger half at the PIP and half at the DIP) is turned by
    the finger's bend, so the manual's angle (:func:`finger_angles`) is that bend.

    Args:
        bends_deg: five bends in degrees, thumb..pinky, each in [0, 180].
    """
    wrist = np.array([320.0, 420.0])
    # Directions in the image (y down), degrees from "up"; segment lengths in pixels.
    spread_deg = {'thumb': -55.0, 'index': -15.0, 'middle': -5.0, 'ring': 5.0, 'pinky': 15.0}
    lengths_px = {'thumb': (35.0, 70.0, 35.0, 30.0)}
    px = np.zeros((len(Hand), 2))
    px[Hand.WRIST] = wrist
    for name, bend_deg in zip(FINGER_NAMES, bends_deg):
        base, second, third, tip = FINGERS[name]
        l0, l1, l2, l3 = lengths_px.get(name, (110.0, 45.0, 28.0, 22.0))
        u = _turned(np.array([0.0, -1.0]), spread_deg[name])
        px[base] = wrist + l0 * u
        if name == 'thumb':  # CMC, MCP on the base line; IP and tip turned by the bend
            px[second] = wrist + l1 * u
            px[third] = px[second] + l2 * _turned(u, bend_deg)
        else:  # MCP, PIP on the base line; DIP turned by half, tip by the whole bend
            px[second] = px[base] + l1 * u
            px[third] = px[second] + l2 * _turned(u, bend_deg / 2.0)
        px[tip] = px[third] + l3 * _turned(u, bend_deg)
    hand = np.zeros((len(Hand), 4))
    hand[:, :2] = px / [width, height]
    hand[:, 3] = 1.0
    return hand


def with_finger_bent(hand, width, height, finger, bend_deg):
    """A real hand with one long finger's tip moved (about its DIP) to give exactly ``bend_deg``.

    The tip keeps its distance from the DIP and stays in the plane of the finger's own
    bend (the 3-D vectors wrist - PIP and DIP - tip), so the hand is the photo's except
    for that one joint.
    """
    _, pip, dip, tip = FINGERS[finger]
    out = np.array(hand, dtype=np.float64, copy=True)
    p = to_points(out, width, height)
    back = p[Hand.WRIST] - p[pip]
    back = back / np.linalg.norm(back)
    distal = p[dip] - p[tip]
    across = distal - np.dot(distal, back) * back
    across = across / np.linalg.norm(across)
    theta = math.radians(bend_deg)
    new_tip = p[dip] - np.linalg.norm(distal) * (math.cos(theta) * back + math.sin(theta) * across)
    out[tip, :3] = new_tip / [width, height, width]
    return out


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


def test_synthetic_hand_has_the_built_angles():
    bends = [12.0, 40.0, 55.0, 90.0, 170.0]
    np.testing.assert_allclose(finger_angles(synthetic_hand(bends), SYNTH_W, SYNTH_H), bends, atol=1e-9)


# The manual's straight threshold is 49 degrees (its thr_angle_s, "tested to ensure stable
# recognition"): a finger bent by 30-49 degrees, as a relaxed open finger often is, still
# counts as straight. A lower default (30) loses those gestures, a higher one (52) calls
# a half-bent finger straight.
@pytest.mark.parametrize('bend_deg', [31.0, 40.0, 48.5])
def test_a_finger_bent_up_to_49_deg_counts_as_straight(bend_deg):
    rules = AngleRules()
    bent_hand = synthetic_hand([bend_deg] * 5)
    assert rules.classify(bent_hand, SYNTH_W, SYNTH_H).gesture == 'five'
    pointing = synthetic_hand([70.0, bend_deg, 120.0, 120.0, 120.0])
    assert rules.classify(pointing, SYNTH_W, SYNTH_H).gesture == 'one'
    two = synthetic_hand([70.0, bend_deg, bend_deg, 120.0, 120.0])
    assert rules.classify(two, SYNTH_W, SYNTH_H).gesture == 'two'


@pytest.mark.parametrize('bend_deg', [49.5, 52.0])
def test_a_finger_bent_past_49_deg_is_not_straight(bend_deg):
    """Between the straight (49) and bent (53 thumb, 65 fingers) thresholds: no gesture."""
    rules = AngleRules()
    assert rules.classify(synthetic_hand([bend_deg] * 5), SYNTH_W, SYNTH_H).gesture == NO_GESTURE
    pointing = synthetic_hand([70.0, bend_deg, 120.0, 120.0, 120.0])
    assert rules.classify(pointing, SYNTH_W, SYNTH_H).gesture == NO_GESTURE


@pytest.mark.parametrize('bend_deg, gesture', [(40.0, 'one'), (52.0, NO_GESTURE)])
def test_real_index_bent_to_a_known_angle(bend_deg, gesture):
    """The index-up photo (index at about 15 degrees) with its index tip bent to ``bend_deg``.

    None of the shared photos has a finger between 30 and 49 degrees (open palms 1-19,
    index up 19, curled fingers above 130), so the real hand's one joint is set.
    """
    hand, w, h = real_hand(hand_media.INDEX_UP)
    bent = with_finger_bent(hand, w, h, 'index', bend_deg)
    angles = finger_angles(bent, w, h)
    assert angles[1] == pytest.approx(bend_deg, abs=1e-6)
    np.testing.assert_allclose(np.delete(angles, 1), np.delete(finger_angles(hand, w, h), 1))
    assert AngleRules().classify(bent, w, h).gesture == gesture
