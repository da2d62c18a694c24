"""The rule sets on real photos (../shared/media), upright and rotated by +-30 degrees."""

import hand_media
import pytest

from sk_tracking.rules.hand import AngleRules, ExtensionRules

RULES = {'hand': AngleRules(), 'drone': ExtensionRules()}

CASES = [
    (hand_media.FIST, 'fist', 1),
    (hand_media.INDEX_UP, 'one', 1),
    (hand_media.OPEN_PALMS, 'five', 2),
]


@pytest.mark.parametrize('rules', sorted(RULES))
@pytest.mark.parametrize('angle_deg', [0, 30, -30])
@pytest.mark.parametrize('rel, expected, n_hands', CASES)
def test_photo_gives_its_gesture_upright_and_tilted(rel, expected, n_hands, angle_deg, rules):
    detection = hand_media.detect(rel, angle_deg)
    hands = hand_media.found_hands(detection)
    assert len(hands) == n_hands, 'MediaPipe found %d hands in %s at %d deg' % (len(hands), rel, angle_deg)
    for side, hand in hands.items():
        result = RULES[rules].classify(hand, detection.width, detection.height)
        assert result.gesture == expected, '%s %s at %+d deg: %s, angles %s' % (
            rel, side, angle_deg, result.gesture, [round(a) for a in result.angles_deg])
        assert result.confidence == 1.0


def test_both_open_palms_get_distinct_sides():
    hands = hand_media.found_hands(hand_media.detect(hand_media.OPEN_PALMS))
    assert set(hands) == {'right_hand', 'left_hand'}


@pytest.mark.parametrize('rel', [hand_media.FIST, hand_media.INDEX_UP, hand_media.OPEN_PALMS])
def test_angles_change_little_when_the_photo_turns(rel):
    """The per-finger angles themselves, not only the labels, survive a 30 degree turn."""
    upright = hand_media.detect(rel, 0)
    for angle_deg in (30, -30):
        turned = hand_media.detect(rel, angle_deg)
        for side, hand in hand_media.found_hands(upright).items():
            a0 = AngleRules().classify(hand, upright.width, upright.height).angles_deg
            other = hand_media.found_hands(turned)[side]
            a1 = AngleRules().classify(other, turned.width, turned.height).angles_deg
            # MediaPipe's own landmarks move a little on a turned image; the pinky of the
            # half-curled index-up hand is the worst (measured up to ~50 deg); the
            # straight and fully bent fingers stay within 15 deg.
            close = sum(abs(x - y) < 15.0 for x, y in zip(a0, a1))
            assert close >= 4, (rel, side, angle_deg, a0, a1)
