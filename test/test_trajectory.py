"""The fingertip trajectory state machine: start, add, de-duplicate, pause, clear."""

import hand_media
import numpy as np
import pytest

from sk_tracking.perception.landmarks import Hand
from sk_tracking.rules.fingertip import IDLE, TRACKING, FingertipConfigError, FingertipTrajectory, draw_trajectory
from sk_tracking.rules.hand import AngleRules


def started(**kwargs):
    t = FingertipTrajectory(**kwargs)
    for _ in range(t.start_frames + 1):
        t.update('one', (0.0, 0.0))
    assert t.state == TRACKING
    return t


def test_one_held_more_than_five_frames_starts_tracking():
    t = FingertipTrajectory()
    for i in range(5):
        assert not t.update('one', (10.0 * i, 0.0))
        assert t.state == IDLE
    assert t.update('one', (50.0, 0.0))
    assert t.state == TRACKING and t.points == []


def test_an_interrupted_one_restarts_the_count():
    t = FingertipTrajectory()
    for _ in range(5):
        t.update('one', (0.0, 0.0))
    t.update('none', (0.0, 0.0))
    for _ in range(5):
        t.update('one', (0.0, 0.0))
    assert t.state == IDLE
    t.update('one', (0.0, 0.0))
    assert t.state == TRACKING


def test_idle_adds_no_points():
    t = FingertipTrajectory()
    for i in range(20):
        t.update('three', (10.0 * i, 0.0))
    assert t.points == [] and t.state == IDLE


def test_tracking_adds_fingertip_points_with_any_gesture_but_pause():
    t = started()
    assert t.update('one', (100.0, 100.0))
    assert t.update('none', (120.0, 100.0))
    assert not t.update('two', (140.0, 100.0))  # the manual's "two" moves without drawing
    assert t.update('fist', (160.0, 100.0))
    assert t.points == [(100.0, 100.0), (120.0, 100.0), (160.0, 100.0)]


def test_points_within_min_step_of_the_last_are_not_added():
    t = started(min_step_px=5.0)
    t.update('one', (100.0, 100.0))
    assert not t.update('one', (103.0, 103.0))  # 4.2 px from the last point
    assert t.update('one', (104.0, 104.0))  # 5.7 px
    assert not t.update("one", (107.0, 106.0))  # 3.6 px
    assert t.points == [(100.0, 100.0), (104.0, 104.0)]


def test_no_hand_adds_nothing_and_keeps_tracking():
    t = started()
    assert not t.update('', None)
    assert t.state == TRACKING and t.points == []


def test_five_clears_and_returns_to_idle():
    t = started()
    for i in range(10):
        t.update('one', (10.0 * i, 0.0))
    assert len(t.points) == 10
    assert t.update('five', (0.0, 0.0))
    assert t.state == IDLE and t.points == []
    t.update('one', (500.0, 0.0))
    assert t.points == []


def test_max_points_drops_the_oldest():
    t = started(max_points=3)
    for i in range(5):
        t.update('one', (10.0 * i, 0.0))
    assert t.points == [(20.0, 0.0), (30.0, 0.0), (40.0, 0.0)]


@pytest.mark.parametrize('kwargs', [dict(start_frames=-1), dict(min_step_px=-2), dict(max_points=1)])
def test_bad_parameters_are_refused(kwargs):
    with pytest.raises(FingertipConfigError):
        FingertipTrajectory(**kwargs)


def test_real_photos_drive_start_draw_and_clear():
    """Gestures of the real index-up and open-palm photos; the tip moves as a finger would."""
    rules = AngleRules()
    det_one = hand_media.detect(hand_media.INDEX_UP)
    det_five = hand_media.detect(hand_media.OPEN_PALMS)
    one = hand_media.found_hands(det_one)['right_hand']
    five = next(iter(hand_media.found_hands(det_five).values()))
    g_one = rules.classify(one, det_one.width, det_one.height).gesture
    g_five = rules.classify(five, det_five.width, det_five.height).gesture
    tip = one[Hand.INDEX_FINGER_TIP, :2] * [det_one.width, det_one.height]
    t = FingertipTrajectory()
    for i in range(12):
        t.update(g_one, tip + [8.0 * i, 0.0])
    assert t.state == TRACKING and len(t.points) == 12 - 6
    t.update(g_five, None)
    assert t.state == IDLE and t.points == []


def test_draw_trajectory_marks_the_pixels_along_the_path():
    image = np.zeros((100, 200, 3), np.uint8)
    draw_trajectory(image, [(10.0, 50.0), (190.0, 50.0)])
    assert image[50, 100].any() and not image[10, 100].any()
