"""The fall rule (height window + torso tilt), the sway motion and the alarm pattern."""

import numpy as np
import pytest

from body_synthetic import H, W, figure
from sk_tracking.body_rules import BodyRuleError
from sk_tracking.fall import CLEAR_BEEP, FALL_ALARM, FallDetector, Sway, parse_alarm_pattern
from sk_tracking.landmarks import Pose


def lying(y_px=420):
    """The figure turned on its side, its torso horizontal at height y_px."""
    pose = figure()
    x = pose[:, 0] * W
    y = pose[:, 1] * H
    pose[:, 0] = (y - 260 + 320) / W  # the old vertical axis becomes horizontal
    pose[:, 1] = (y_px + (x - 320) * 0.2) / H
    return pose


def sitting_low():
    """Upright torso, but the whole body low in the image (sitting on the floor)."""
    pose = figure(shift=(0, 0))
    pose[:, 1] = np.clip(pose[:, 1] * 0.4 + 0.7, 0, 1)
    return pose


def test_standing_is_not_a_fall():
    d = FallDetector()
    assert not any(d.update(figure(), W, H) for _ in range(6))


def test_lying_is_a_fall_after_one_window():
    d = FallDetector()
    assert [d.update(lying(), W, H) for _ in range(4)] == [False, False, True, True]


def test_lying_mid_image_is_a_fall():
    d = FallDetector()
    assert [d.update(lying(240), W, H) for _ in range(3)][-1]


def test_sitting_low_is_not_a_fall():
    pose = sitting_low()
    d = FallDetector()
    assert np.mean(pose[:, 1] * H) > H - 120  # the manual's height rule alone would fire
    assert not any(d.update(pose, W, H) for _ in range(6))


def test_window_needs_two_of_three_frames():
    d = FallDetector()
    assert [d.update(p, W, H) for p in (lying(), figure(), figure())] == [False, False, False]
    assert [d.update(p, W, H) for p in (lying(), figure(), lying())] == [False, False, True]
    # Up again: a window with one fallen frame or none clears the state.
    assert [d.update(p, W, H) for p in (figure(), figure(), lying())] == [True, True, False]


def test_nobody_is_not_a_fall():
    d = FallDetector()
    assert not any(d.update(None, W, H) for _ in range(3))


def test_margin_is_a_parameter():
    pose = lying(420)
    tilted = pose.copy()
    # Margin 0: nothing is low; a 45-degree tilt then needs the lying threshold.
    assert FallDetector(margin_px=0, lying_deg=100).frame_is_fallen(pose, W, H) is False
    assert FallDetector(margin_px=120, lying_deg=100).frame_is_fallen(tilted, W, H) is True


def test_bad_parameters_are_named():
    with pytest.raises(BodyRuleError, match='margin_px'):
        FallDetector(margin_px=-1)
    with pytest.raises(BodyRuleError, match='fall_frames'):
        FallDetector(window_frames=3, fall_frames=4)


def test_sway_alternates_and_stops():
    s = Sway(0.2, 0.2)
    assert [s.linear_x(t, True) for t in (10.0, 10.1, 10.25, 10.45, 10.65)] == [0.2, 0.2, -0.2, 0.2, -0.2]
    assert s.linear_x(10.7, False) == 0.0
    assert s.linear_x(11.0, True) == 0.2  # a new sway starts forward


def test_alarm_patterns():
    assert FALL_ALARM.frequency_hz == 1000 and FALL_ALARM.on_time_s == 0.1 and FALL_ALARM.off_time_s == 0.1
    assert CLEAR_BEEP.repeat == 1
    p = parse_alarm_pattern({'frequency_hz': 900, 'on_time_s': 0.2, 'off_time_s': 0.1, 'repeat': 0})
    assert p.frequency_hz == 900
    with pytest.raises(BodyRuleError, match='alarm.on_time_s'):
        parse_alarm_pattern({'frequency_hz': 900, 'on_time_s': -1, 'off_time_s': 0.1, 'repeat': 0})
