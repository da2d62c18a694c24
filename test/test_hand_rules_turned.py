"""The hand rules on real hands turned out of the image plane (about the vertical axis).

The landmarks of real hands (the shared photos, the labelled ASL video, the registry's
Sports2D video) are turned numerically by up to 70 degrees (``hand_media.turn_landmarks``),
as a person turns a hand side-on to the camera. The manual's 2-D angles read a side-on
fist as ``hand_heart`` (its thumb projects straight); the 3-D angles and hand frame
keep every gesture.
"""

import hand_media
import labelled_video
import media
import numpy as np
import pytest

from sk_tracking.perception.landmarks import FINGERS
from sk_tracking.rules.hand import (ANGLE_GESTURES, EXTENSION_GESTURES, FINGER_NAMES, NO_GESTURE, AngleRules,
                                    ExtensionRules, finger_angles, in_hand_frame)

RULES = {'hand': AngleRules(), 'drone': ExtensionRules()}
VOCABULARY = {'hand': ANGLE_GESTURES, 'drone': EXTENSION_GESTURES}

TURNS_DEG = (-70, -60, -45, -30, 30, 45, 60, 70)

PHOTOS = [
    (hand_media.FIST, 'fist'),
    (hand_media.INDEX_UP, 'one'),
    (hand_media.OPEN_PALMS, 'five'),
]


pytestmark = pytest.mark.slow  # real media through MediaPipe over many frames: make test only, not make test-fast


def photo_hands(rel):
    detection = hand_media.detect(rel)
    return [(side, hand, detection.width, detection.height)
            for side, hand in sorted(hand_media.found_hands(detection).items())]


def video_hands():
    """(frame, label, hand, width, height) of the ASL video's labelled frames with a hand."""
    frames = labelled_video.detections(media.shared(labelled_video.ASL_VIDEO))
    return labelled_video.labelled_hands(frames, labelled_video.ASL_LABELS)


@pytest.mark.parametrize('rules', sorted(RULES))
@pytest.mark.parametrize('angle_deg', TURNS_DEG)
@pytest.mark.parametrize('rel, expected', PHOTOS)
def test_photo_hand_turned_side_on_keeps_its_gesture(rel, expected, angle_deg, rules):
    for side, hand, w, h in photo_hands(rel):
        turned = hand_media.turn_landmarks(hand, angle_deg, w, h)
        result = RULES[rules].classify(turned, w, h)
        assert result.gesture == expected, '%s %s turned %+d deg: %s, angles %s' % (
            rel, side, angle_deg, result.gesture, [round(a) for a in result.angles_deg])


@pytest.mark.parametrize('angle_deg', TURNS_DEG)
def test_a_fist_seen_side_on_stays_a_fist(angle_deg):
    """The fist photo and every fist frame of the ASL video, turned: still fists, thumb still bent."""
    fists = [(hand, w, h) for _, hand, w, h in photo_hands(hand_media.FIST)]
    fists += [(hand, w, h) for _, label, hand, w, h in video_hands() if label == 'fist']
    assert len(fists) > 100
    wrong = []
    for i, (hand, w, h) in enumerate(fists):
        turned = hand_media.turn_landmarks(hand, angle_deg, w, h)
        thumb_deg = finger_angles(turned, w, h)[0]
        gestures = [RULES[name].classify(turned, w, h).gesture for name in sorted(RULES)]
        if gestures != ['fist', 'fist'] or not thumb_deg > AngleRules().thumb_bent_deg:
            wrong.append((i, gestures, round(thumb_deg)))
    assert not wrong, 'turned %+d deg, %d of %d fists misread: %s' % (angle_deg, len(wrong), len(fists),
                                                                      wrong[:10])


@pytest.mark.parametrize('rules', sorted(RULES))
def test_labelled_video_hands_turned_keep_their_labels(rules):
    """Every labelled ASL frame turned by up to 70 degrees gives the gesture it gives upright,
    and that gesture is the label's (at least 95 % of frames, as upright)."""
    rule_set, names = RULES[rules], VOCABULARY[rules]
    hands = video_hands()
    for angle_deg in TURNS_DEG:
        right, changed = 0, []
        for index, label, hand, w, h in hands:
            upright = rule_set.classify(hand, w, h).gesture
            turned = rule_set.classify(hand_media.turn_landmarks(hand, angle_deg, w, h), w, h).gesture
            if turned != upright:
                changed.append((index, upright, turned))
            right += turned == (label if label in names else NO_GESTURE)
        assert not changed, 'turned %+d deg: %s' % (angle_deg, changed[:10])
        assert right >= 0.95 * len(hands), 'turned %+d deg: %d of %d right' % (angle_deg, right, len(hands))


@pytest.mark.parametrize('rules', sorted(RULES))
def test_registry_video_hands_turned_keep_their_gesture(rules):
    """A fresh clone's media: Holistic's small, moving hands of the Sports2D video, whatever
    gesture they show upright, show it turned."""
    hands = hand_media.registry_video_hands()
    assert len(hands) >= 10, 'Holistic found only %d hands' % len(hands)
    for index, side, hand, w, h in hands:
        upright = RULES[rules].classify(hand, w, h).gesture
        for angle_deg in (-60, 60):
            turned = RULES[rules].classify(hand_media.turn_landmarks(hand, angle_deg, w, h), w, h).gesture
            assert turned == upright, (index, side, angle_deg, upright, turned)


def extensions(hand, w, h):
    """What the drone rules compare with their margins, palm lengths, thumb..pinky: the thumb
    tip's reach past its MCP to the side, each long finger's tip past its PIP along the hand."""
    q = in_hand_frame(hand, w, h)
    _, thumb_mcp, _, thumb_tip = FINGERS['thumb']
    out = [q[thumb_tip, 0] - q[thumb_mcp, 0]]
    for name in FINGER_NAMES[1:]:
        _, pip, _, tip = FINGERS[name]
        out.append(q[tip, 1] - q[pip, 1])
    return out


@pytest.mark.parametrize('rel, expected', PHOTOS)
def test_facing_camera_angles_keep_the_manuals_meaning(rel, expected):
    """On the photos (hands facing the camera) the 3-D angles are the manual's 2-D ones
    within 5 degrees wherever a threshold could matter (below 90), every finger keeps
    its straight/bent state, and the drone rules' fingers their extended state (their
    reach within 0.05 palm lengths)."""
    rules = AngleRules()
    for side, hand, w, h in photo_hands(rel):
        flat = hand[:, :2]  # no depth: the manual's own 2-D angles
        a3, a2 = np.array(finger_angles(hand, w, h)), np.array(finger_angles(flat, w, h))
        near = a2 < 90.0
        assert np.all(np.abs(a3 - a2)[near] < 5.0), (rel, side, a2.round(1), a3.round(1))

        def states(angles):
            return ['S' if a < rules.straight_deg else
                    'B' if a > (rules.thumb_bent_deg if i == 0 else rules.bent_deg) else '-'
                    for i, a in enumerate(angles)]
        assert states(a3) == states(a2), (rel, side, a2.round(1), a3.round(1))
        assert rules.classify(hand, w, h).gesture == rules.classify(flat, w, h).gesture == expected
        np.testing.assert_allclose(extensions(hand, w, h), extensions(flat, w, h), atol=0.05)
        drone = ExtensionRules()
        assert drone.extended(hand, w, h) == drone.extended(flat, w, h)


@pytest.mark.parametrize('rules, rel, angle_deg, misread', [
    ('hand', hand_media.FIST, 70, 'hand_heart'),
    ('drone', hand_media.OPEN_PALMS, 70, 'four'),
])
def test_the_image_projection_alone_misreads_a_turned_hand(rules, rel, angle_deg, misread):
    """Why 3-D: the same turned landmarks without their depth (the manual's and the report's
    2-D view) give a wrong gesture; so the turn is a real test, not a no-op."""
    misreadings = []
    for side, hand, w, h in photo_hands(rel):
        turned = hand_media.turn_landmarks(hand, angle_deg, w, h)
        misreadings.append(RULES[rules].classify(turned[:, :2], w, h).gesture)
    assert misread in misreadings, misreadings
