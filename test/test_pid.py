"""PID wrapper and pan-tilt following: convergence on a moving target, never past the joint limits."""

import math

import hand_media
import pytest

from sk_tracking.control.pan_tilt import JointLimits, PanTiltError, PanTiltFollower, hand_centre_px
from sk_tracking.sim.pan_tilt import PinholeView, SimulatedPanTilt
from sk_tracking.control.pid import PID, PIDError

LIMITS = JointLimits(-1.0, 1.0, -0.5, 0.6)


def close_loop(azimuth_fn, elevation_fn, seconds=8.0, dt_s=1 / 30.0, kp=3.0, ki=0.5, kd=0.05):
    view = PinholeView()
    follower = PanTiltFollower(PID(kp, ki, kd, -1.5, 1.5), PID(kp, ki, kd, -1.5, 1.5), LIMITS)
    sim = SimulatedPanTilt(LIMITS, max_speed_rps=3.0)
    log = []
    for i in range(int(seconds / dt_s)):
        t = i * dt_s
        az, el = azimuth_fn(t), elevation_fn(t)
        centre = view.project(az, el, *sim.position)
        target = follower.update(centre, view.width, view.height, dt_s)
        sim.command(*target)
        sim.step(dt_s)
        log.append((t, az, el, tuple(sim.position), target))
    return log


def test_pid_output_is_proportional_and_limited():
    pid = PID(2.0, 0.0, 0.0, -1.0, 1.0)
    assert pid.update(0.25, 0.1) == pytest.approx(0.5)
    assert pid.update(3.0, 0.1) == 1.0
    assert pid.update(-3.0, 0.1) == -1.0


def test_pid_integral_removes_a_constant_error_and_does_not_wind_up():
    pid = PID(0.0, 1.0, 0.0, -0.5, 0.5)
    outs = [pid.update(1.0, 0.1) for _ in range(100)]
    assert outs[4] == pytest.approx(0.5)
    assert max(outs) == 0.5
    # After saturation, a reversed error brings the output down at once (no wound-up integral).
    assert pid.update(-1.0, 0.1) < 0.5


@pytest.mark.parametrize('kwargs', [dict(kp=-1), dict(kp=1, ki=float('nan')), dict(kp=1, output_min=1, output_max=0)])
def test_pid_bad_gains_are_refused(kwargs):
    with pytest.raises(PIDError):
        PID(**kwargs)


def test_follower_converges_on_a_moving_hand():
    log = close_loop(lambda t: 0.4 * math.sin(0.5 * t), lambda t: 0.2 + 0.1 * math.sin(0.4 * t))
    tail = [r for r in log if r[0] > 4.0]
    worst = max(max(abs(az - pos[0]), abs(el - pos[1])) for _, az, el, pos, _ in tail)
    assert worst < 0.05, worst  # rad, after the first 4 s


def test_follower_never_passes_the_joint_limits_when_the_hand_goes_beyond():
    log = close_loop(lambda t: min(1.6, 0.5 * t), lambda t: -0.2 - 0.3 * t, seconds=6.0, kp=8.0, ki=2.0)
    for _, _, _, pos, target in log:
        assert LIMITS.pan_min <= target[0] <= LIMITS.pan_max and LIMITS.tilt_min <= target[1] <= LIMITS.tilt_max
        assert LIMITS.pan_min <= pos[0] <= LIMITS.pan_max and LIMITS.tilt_min <= pos[1] <= LIMITS.tilt_max
    assert log[-1][3][0] == pytest.approx(LIMITS.pan_max)  # it waits at the limit
    assert log[-1][3][1] == pytest.approx(LIMITS.tilt_min)


def test_follower_holds_still_when_the_hand_is_lost():
    follower = PanTiltFollower(PID(3.0, 1.0), PID(3.0, 1.0), LIMITS)
    follower.update((600.0, 100.0), 640, 480, 0.1)
    held = follower.update(None, 640, 480, 0.1)
    assert follower.update(None, 640, 480, 0.1) == held


def test_bad_limits_are_refused():
    with pytest.raises(PanTiltError):
        SimulatedPanTilt(JointLimits(1.0, -1.0, 0, 1))
    with pytest.raises(PanTiltError, match='home'):
        PanTiltFollower(PID(1), PID(1), LIMITS, home=(2.0, 0.0))


def test_hand_centre_of_a_real_hand_lies_on_the_palm():
    det = hand_media.detect(hand_media.INDEX_UP)
    hand = hand_media.found_hands(det)['right_hand']
    x, y = hand_centre_px(hand, det.width, det.height)
    xs, ys = hand[:, 0] * det.width, hand[:, 1] * det.height
    assert xs.min() < x < xs.max() and ys.min() < y < ys.max()
