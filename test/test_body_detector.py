"""The body cue (sk_tracking.people.body_detector): anchors, decoding, and the wheel's model on real pixels."""

import cv2
import numpy as np
import pytest
from media import registry

from sk_tracking.people.body_detector import (INPUT_SIZE, PoseBodyDetector, body_box, decode, ssd_anchors, suppress,
                                              upright)
from sk_tracking.people.boxes import Box


def test_anchors_match_the_models_2254_outputs_in_grid_order():
    anchors = ssd_anchors()
    assert anchors.shape == (28 * 28 * 2 + 14 * 14 * 2 + 7 * 7 * 6, 2) == (2254, 2)
    assert np.allclose(anchors[0], anchors[1]) and np.allclose(anchors[0], [0.5 / 28, 0.5 / 28])
    assert np.allclose(anchors[2], [1.5 / 28, 0.5 / 28])
    stride32 = anchors[28 * 28 * 2 + 14 * 14 * 2:]
    assert np.allclose(stride32[:6], [0.5 / 7, 0.5 / 7]) and np.allclose(stride32[6], [1.5 / 7, 0.5 / 7])


def test_decode_offsets_keypoints_from_their_anchor_and_keeps_scores_above_the_threshold():
    anchors = np.array([[0.25, 0.5], [0.75, 0.5]])
    raw = np.zeros((2, 12))
    raw[1, 4:12] = [22.4, -22.4, 0, -44.8, 0, 0, 0, 0]  # input pixels
    found = decode(raw, np.array([-3.0, 3.0]), anchors, 0.5)
    assert len(found) == 1
    score, keypoints = found[0]
    assert score == pytest.approx(1 / (1 + np.exp(-3.0)))
    assert np.allclose(keypoints[0], [0.75 + 22.4 / INPUT_SIZE, 0.5 - 0.1])
    assert np.allclose(keypoints[1], [0.75, 0.3])


def test_body_box_is_the_square_around_the_whole_body_circle_and_upside_down_is_dropped():
    standing = np.array([[100.0, 200.0], [100.0, 50.0], [100, 120], [100, 60]])
    assert body_box(standing) == Box(-50.0, 50.0, 300.0, 300.0)
    assert upright(standing) and upright(np.array([[0.0, 0], [10, 2], [0, 0], [0, 0]]))
    assert not upright(np.array([[0.0, 0], [0, 10], [0, 0], [0, 0]]))


def test_suppress_keeps_the_best_of_overlapping_bodies():
    from sk_tracking.people.body_detector import BodyDetection
    a = BodyDetection(Box(0, 0, 100, 100), 0.9, None)
    b = BodyDetection(Box(10, 0, 100, 100), 0.95, None)
    c = BodyDetection(Box(300, 0, 100, 100), 0.6, None)
    assert suppress([a, b, c]) == [b, c]


@pytest.fixture(scope='module')
def detector():
    model = PoseBodyDetector()
    yield model
    model.close()


def test_the_wheels_model_finds_both_astronauts_side_by_side(detector):
    """Registry media on a fresh clone: two people, one of them mirrored."""
    astronaut = cv2.imread(registry('astronaut.png'))
    pair = np.hstack([astronaut, cv2.flip(astronaut, 1)])
    found = detector.detect(pair)
    assert len(found) == 2, found
    width = astronaut.shape[1]
    assert sorted(int(d.keypoints[2, 0] >= width) for d in found) == [0, 1], 'one body on each half'
    assert all(d.score > 0.8 for d in found)
