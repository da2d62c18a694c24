"""The fall rule (height window + torso tilt), the sway motion and the alarm pattern."""

import numpy as np
import pytest
from body_synthetic import H, W, figure

from sk_tracking.perception.landmarks import Pose
from sk_tracking.rules.body import BodyRuleError, pixel_points
from sk_tracking.rules.fall import CLEAR_BEEP, FALL_ALARM, FallDetector, Sway, parse_alarm_pattern, torso_tilt_deg


def lying(y_px=420):
    """The figure turned on its side, its torso horizontal at height y_px."""
    pose = figure()
    x = pose[:, 0] * W
    y = pose[:, 1] * H
    pose[:, 0] = (y - 260 + 320) / W  # the old vertical axis becomes horizontal
    pose[:, 1] = (y_px + (x - 320) * 0.2) / H
    return pose


def tilted(angle_deg, mean_y_px, scale=0.3):
    """The standing figure turned by ``angle_deg`` about its hip midpoint (head towards +x).

    Scaled by ``scale`` (a person further away, so the turned figure fits the image) and
    moved so that the mean landmark height is ``mean_y_px``, the quantity the height
    rule compares with the image height minus the margin.
    """
    pose = figure()
    px = pose[:, :2] * [W, H]
    hips = (px[Pose.LEFT_HIP] + px[Pose.RIGHT_HIP]) / 2.0
    theta = np.radians(angle_deg)
    # y points down: this matrix takes "up" (0, -1) to (sin, -cos), a lean to +x.
    rot = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    px = (px - hips) @ rot.T * scale
    px += [W / 2.0, mean_y_px - px[:, 1].mean()]
    assert (px >= 0).all() and (px <= [W, H]).all(), 'the turned figure leaves the image'
    pose[:, :2] = px / [W, H]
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


LOW_Y_PX = H - 100  # 20 px into the default 120 px margin of the bottom: "low"
MID_Y_PX = H / 2.0  # well above it


@pytest.mark.parametrize('angle_deg', [20.0, 45.0, -45.0, 90.0])
def test_tilted_figure_has_that_torso_tilt(angle_deg):
    for y_px in (LOW_Y_PX, MID_Y_PX):
        pose = tilted(angle_deg, y_px)
        assert torso_tilt_deg(pixel_points(pose, W, H)) == pytest.approx(abs(angle_deg), abs=1e-9)
        assert np.mean(pose[:, 1] * H) == pytest.approx(y_px)


@pytest.mark.parametrize('angle_deg', [45.0, -45.0])
def test_a_45_deg_tilt_is_a_fall_only_when_low(angle_deg):
    """Defaults tilted_deg=35, lying_deg=60: 45 degrees (either way) is tilted but not lying."""
    low, mid = tilted(angle_deg, LOW_Y_PX), tilted(angle_deg, MID_Y_PX)
    assert FallDetector().frame_is_fallen(low, W, H) is True  # low and tilted past 35
    assert FallDetector().frame_is_fallen(mid, W, H) is False  # not low, and below 60
    # The tilt threshold decides for a low body: 45 degrees is not past 50.
    assert FallDetector(tilted_deg=50.0).frame_is_fallen(low, W, H) is False
    # The lying threshold decides anywhere: 45 degrees is past 40.
    assert FallDetector(lying_deg=40.0).frame_is_fallen(mid, W, H) is True


def test_low_but_barely_tilted_is_not_a_fall():
    assert FallDetector().frame_is_fallen(tilted(20.0, LOW_Y_PX), W, H) is False


def test_lying_is_a_fall_anywhere():
    assert FallDetector().frame_is_fallen(tilted(90.0, MID_Y_PX), W, H) is True
    assert FallDetector().frame_is_fallen(tilted(65.0, MID_Y_PX), W, H) is True


def test_margin_is_a_parameter():
    low = tilted(45.0, LOW_Y_PX)
    # Margin 0: nothing is low, and 45 degrees is below the lying threshold (60).
    assert FallDetector(margin_px=0).frame_is_fallen(low, W, H) is False
    assert FallDetector(margin_px=120).frame_is_fallen(low, W, H) is True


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
