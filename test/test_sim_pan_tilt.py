"""The simulated pan-tilt: joints move towards their targets at a bounded speed and stay
inside their limits; the pinhole view puts a hand where the camera's pan and tilt say."""

import math

import pytest

from sk_tracking.control.pan_tilt import JointLimits, PanTiltError
from sk_tracking.sim.pan_tilt import PinholeView, SimulatedPanTilt

LIMITS = JointLimits(-1.0, 1.0, -0.5, 0.6)


def test_joints_move_at_most_their_speed_and_reach_the_target():
    sim = SimulatedPanTilt(LIMITS, max_speed_rps=2.0)
    sim.command(0.5, -0.3)
    assert sim.step(0.1) == pytest.approx((0.2, -0.2))
    for _ in range(10):
        position = sim.step(0.1)
    assert position == pytest.approx((0.5, -0.3))


def test_targets_beyond_the_limits_are_clamped():
    sim = SimulatedPanTilt(LIMITS, max_speed_rps=100.0)
    sim.command(5.0, -5.0)
    assert sim.target == [1.0, -0.5]
    assert sim.step(1.0) == (1.0, -0.5)


def test_bad_limits_or_speed_are_refused():
    with pytest.raises(PanTiltError, match='pan_min < pan_max'):
        SimulatedPanTilt(JointLimits(1.0, -1.0, 0.0, 1.0))
    with pytest.raises(PanTiltError, match='max_speed_rps'):
        SimulatedPanTilt(LIMITS, max_speed_rps=0.0)


def test_the_view_puts_a_hand_left_of_centre_when_it_is_left_of_the_camera():
    view = PinholeView(640, 480, math.radians(60.0))
    assert view.project(0.0, 0.0, 0.0, 0.0) == (320.0, 240.0)
    x, y = view.project(0.2, 0.1, 0.0, 0.0)
    assert x < 320.0 and y < 240.0  # left and above
    assert view.project(0.2, 0.1, 0.2, 0.1) == pytest.approx((320.0, 240.0))  # the camera turned to it
    assert view.project(math.pi, 0.0, 0.0, 0.0) is None  # behind the camera
