"""Node health for /diagnostics without ROS: event rates and ages, robot control's and the
detector's status (level, message, values)."""

import pytest

from sk_tracking.control.robot_control import RobotControl
from sk_tracking.core.health import OK, WARN, EventRate
from sk_tracking.learning.detector import FrameResult
from sk_tracking.learning.detector_health import detector_status


class FakeClock:
    def __init__(self, now=10.0):
        self.now = now

    def __call__(self):
        return self.now


def test_event_rate_and_age():
    clock = FakeClock()
    rate = EventRate(window_s=2.0, clock=clock)
    assert rate.rate_hz() == 0.0 and rate.age_s() is None
    for _ in range(21):
        rate.tick()
        clock.now += 0.05
    assert rate.rate_hz() == pytest.approx(20.0)
    assert rate.age_s() == pytest.approx(0.05)
    clock.now += 5.0  # silence longer than the window: no rate, the age keeps growing
    assert rate.rate_hz() == 0.0 and rate.age_s() == pytest.approx(5.05)
    assert rate.count == 21


def values(status):
    return dict(status.values)


def test_robot_control_reports_moving_then_stopped_on_timeout_with_the_reason():
    clock = FakeClock()
    rc = RobotControl(lambda v: None, linear_speed_mps=0.2, timeout_s=0.5, max_linear_accel_mps2=5.0,
                      clock=clock, wall_clock=clock)
    status = rc.status()
    assert (status.level, status.message) == (WARN, 'stopped (not started); no gesture yet')
    for _ in range(20):
        clock.now += 0.05
        rc.apply_gesture('GO', 'GO')
        rc.publish_once_in_cmd_vel()
    status = rc.status()
    assert (status.level, status.message) == (OK, 'moving')
    assert values(status)['state'] == 'moving' and values(status)['linear_mps'] == '0.2'
    assert float(values(status)['gesture_rate_hz']) == pytest.approx(20.0)
    clock.now += 0.6
    rc.publish_once_in_cmd_vel()
    status = rc.status()
    assert status.level == WARN
    assert status.message == 'stopped (no gesture for 0.50 s); no gesture for 0.6 s'
    assert values(status)['state'] == 'stopped' and values(status)['stop_reason'] == 'no gesture for 0.50 s'


def test_robot_control_status_shows_the_tuned_values():
    rc = RobotControl(lambda v: None, max_linear_mps=0.5)
    rc.tune(max_linear_mps=0.25)
    assert values(rc.status())['max_linear_mps'] == '0.25'


class Detector:
    default_threshold = 0.7

    class smoother:
        frames = 3


def test_detector_status_ok_while_landmarks_arrive_warn_when_they_stop():
    clock = FakeClock()
    inputs, gestures = EventRate(clock=clock), EventRate(clock=clock)
    status = detector_status(Detector, inputs, gestures, 0, None, 2.0)
    assert (status.level, status.message) == (WARN, 'no landmarks yet')
    for _ in range(11):
        inputs.tick()
        gestures.tick()
        clock.now += 0.1
    last = FrameResult('GO', 0.91, 'GO', 'GO', 0.91, '')
    status = detector_status(Detector, inputs, gestures, 2, last, 2.0)
    assert (status.level, status.message) == (OK, 'recognising GO (0.91)')
    assert values(status)['input_rate_hz'] == '10.0' and values(status)['dropped_messages'] == '2'
    assert values(status)['smoothing_frames'] == '3' and values(status)['threshold'] == '0.7'
    below = FrameResult('', 0.0, '', 'GO', 0.5, 'below threshold 0.70')
    assert detector_status(Detector, inputs, gestures, 2, below, 2.0).message == 'nothing recognised (below threshold 0.70)'
    clock.now += 3.0
    status = detector_status(Detector, inputs, gestures, 2, last, 2.0)
    assert (status.level, status.message) == (WARN, 'no landmarks for 3.1 s')


def test_simulator_status_moving_stopped_rates_and_real_time_factor():
    from sk_tracking.sim.health import SimulatorHealth
    clock = FakeClock()
    health = SimulatorHealth(clock=clock)
    assert health.status(0.0, (0.0, 0.0)).message == 'stopped'
    for _ in range(11):
        health.commands.tick()
        health.states.tick()
        clock.now += 0.1
    status = health.status(4.4, (0.3, 0.0))  # 4.4 simulated s in 1.1 wall s: 4x real time
    assert (status.level, status.message) == (OK, 'moving')
    assert values(status)['real_time_factor'] == '4.00' and values(status)['command_rate_hz'] == '10.0'
    assert values(status)['last_command_age_s'] == '0.10'
    health.behind_s = 2.5
    status = health.status(4.5, (0.0, 0.0))
    assert (status.level, status.message) == (WARN, 'stopped; 2.5 s behind real time')
    assert health.status(4.5, None).message.startswith('arm only')


def test_simulator_status_has_no_real_time_factor_across_a_reset():
    from sk_tracking.sim.health import SimulatorHealth
    clock = FakeClock()
    health = SimulatorHealth(clock=clock)
    health.status(10.0, (0.0, 0.0))
    clock.now += 1.0
    assert values(health.status(0.5, (0.0, 0.0)))['real_time_factor'] == ''  # the replay started over
    clock.now += 1.0
    assert values(health.status(1.5, (0.0, 0.0)))['real_time_factor'] == '1.00'
