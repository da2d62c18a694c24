"""RobotControl: the report's API with REP 103 signs, the watchdog, limits and stop rules."""

import math
import threading

import pytest

from sk_tracking.params import MISSING, ParameterError
from sk_tracking.robot_control import (ZERO, RobotControl, Velocity, Watchdog,
                                       robot_control_config)


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def make(**kwargs):
    clock = FakeClock()
    published, warnings = [], []
    kwargs.setdefault('max_linear_accel_mps2', 100.0)   # no ramp unless a test wants one
    kwargs.setdefault('max_angular_accel_radps2', 100.0)
    rc = RobotControl(published.append, clock=clock, warn=warnings.append, **kwargs)
    return rc, clock, published, warnings


def run(rc, clock, seconds, rate_hz=20.0, feed=None):
    """Ticks at rate_hz for ``seconds``; ``feed`` is called before each tick (a gesture)."""
    out = []
    for _ in range(int(round(seconds * rate_hz))):
        clock.now += 1.0 / rate_hz
        if feed:
            feed()
        out.append(rc.publish_once_in_cmd_vel())
    return out


# --- the report's API, REP 103 signs -------------------------------------------------------

def test_move_straight_publishes_positive_linear():
    rc, _, published, _ = make()
    rc.move_straight()
    assert published == [Velocity(0.1, 0.0)]


def test_move_back_publishes_negative_linear():
    rc, _, published, _ = make()
    rc.move_back()
    assert published == [Velocity(-0.1, 0.0)]


def test_turn_left_is_counter_clockwise_rep103():
    rc, _, published, _ = make()
    rc.turn_left()
    assert published[-1].angular_radps > 0 and published[-1].linear_mps == 0


def test_turn_right_is_clockwise_rep103():
    rc, _, published, _ = make()
    rc.turn_right()
    assert published[-1].angular_radps < 0


def test_stop_publishes_zero_even_when_idle():
    rc, _, published, _ = make()
    rc.stop()
    assert published == [ZERO]


def test_speeds_are_parameters_report_variant_0_05():
    rc, clock, published, _ = make(linear_speed_mps=0.05, angular_speed_radps=0.3)
    rc.move_straight()
    clock.now += 0.05
    rc.turn_left()
    assert published == [Velocity(0.05, 0.0), Velocity(0.0, 0.3)]


# --- gesture actions -------------------------------------------------------------------------

@pytest.mark.parametrize('action, expected', [('GO', (0.1, 0.0)), ('BACK', (-0.1, 0.0)),
                                              ('LEFT', (0.0, 0.2)), ('RIGHT', (0.0, -0.2))])
def test_motion_actions(action, expected):
    rc, clock, _, _ = make(angular_speed_radps=0.2)
    out = run(rc, clock, 0.2, feed=lambda: rc.apply_gesture('some_class', action))
    assert out[-1] == Velocity(*expected)


def test_publishes_steadily_while_action_holds():
    rc, clock, published, _ = make()
    run(rc, clock, 1.0, feed=lambda: rc.apply_gesture('GO', 'GO'))
    # One Twist at once when GO arrives, then one per tick.
    assert len(published) == 21 and all(v == Velocity(0.1, 0.0) for v in published)


def test_a_changed_command_is_published_at_once_not_at_the_next_tick():
    rc, clock, published, _ = make()
    rc.apply_gesture('GO', 'GO')
    assert published == [Velocity(0.1, 0.0)]
    rc.apply_gesture('GO', 'GO')  # the same command: waits for the tick
    assert len(published) == 1
    rc.apply_gesture('', '')      # nobody: the stop goes out immediately
    assert published[-1] == ZERO and len(published) == 2


def test_silent_before_first_motion():
    rc, clock, published, _ = make()
    run(rc, clock, 1.0)
    assert published == []


@pytest.mark.parametrize('name, action, reason', [
    ('', '', 'nobody in view'), ('', 'GO', 'nobody in view'), ('STOP', 'STOP', 'STOP'),
    ('GO', '', 'no action for GO'), ('up', 'TAKEOFF', 'TAKEOFF')])
def test_stops_on_nobody_stop_no_action_and_non_base_actions(name, action, reason):
    rc, clock, published, _ = make()
    run(rc, clock, 0.5, feed=lambda: rc.apply_gesture('GO', 'GO'))
    assert published[-1] == Velocity(0.1, 0.0)
    rc.apply_gesture(name, action)
    assert rc.publish_once_in_cmd_vel() == ZERO
    assert rc.stop_reason == reason


def test_unknown_action_stops_and_warns():
    rc, clock, _, warnings = make()
    run(rc, clock, 0.5, feed=lambda: rc.apply_gesture('GO', 'GO'))
    rc.apply_gesture('GO', 'WARP')
    assert rc.publish_once_in_cmd_vel() == ZERO
    assert any("unknown action 'WARP'" in w for w in warnings)


def test_zero_repeated_then_silent():
    rc, clock, published, _ = make(stop_repeats=3)
    run(rc, clock, 0.5, feed=lambda: rc.apply_gesture('GO', 'GO'))
    del published[:]
    rc.apply_gesture('STOP', 'STOP')
    out = run(rc, clock, 1.0, feed=lambda: rc.apply_gesture('STOP', 'STOP'))
    assert published == [ZERO, ZERO, ZERO]
    assert out[3:] == [None] * (len(out) - 3)


# --- watchdog ----------------------------------------------------------------------------------

def test_watchdog_expires_after_timeout():
    clock = FakeClock()
    dog = Watchdog(0.5, clock)
    assert dog.expired()
    dog.feed()
    clock.now += 0.5
    assert not dog.expired()
    clock.now += 0.01
    assert dog.expired()


def test_stops_when_gestures_stop_arriving():
    rc, clock, published, _ = make(timeout_s=0.5)
    run(rc, clock, 0.5, feed=lambda: rc.apply_gesture('GO', 'GO'))
    last_gesture_s = clock.now
    out = run(rc, clock, 1.0)
    first_zero = out.index(ZERO)
    stop_after_s = (first_zero + 1) / 20.0
    assert all(v == Velocity(0.1, 0.0) for v in out[:first_zero])
    assert 0.5 <= stop_after_s <= 0.55 + 1e-9, stop_after_s
    assert rc.stop_reason.startswith('no gesture for 0.50 s')
    assert clock.now > last_gesture_s


def test_gestures_arriving_keep_it_moving_past_timeout():
    rc, clock, _, _ = make(timeout_s=0.5)
    out = run(rc, clock, 3.0, feed=lambda: rc.apply_gesture('GO', 'GO'))
    assert ZERO not in out


def test_explicit_api_call_is_also_watched():
    rc, clock, _, _ = make(timeout_s=0.5)
    rc.move_straight()
    out = run(rc, clock, 1.0)
    assert out[-1] is None and ZERO in out


# --- limits ------------------------------------------------------------------------------------

def test_acceleration_is_limited():
    rc, clock, _, _ = make(linear_speed_mps=0.4, max_linear_accel_mps2=1.0)
    out = run(rc, clock, 1.0, feed=lambda: rc.apply_gesture('GO', 'GO'))
    speeds = [v.linear_mps for v in out]
    steps = [b - a for a, b in zip([0.0] + speeds, speeds)]
    assert max(steps) <= 1.0 / 20.0 + 1e-9
    assert speeds[0] == pytest.approx(0.05)
    assert speeds[-1] == pytest.approx(0.4)


def test_acceleration_limit_uses_at_most_one_period_after_a_gap():
    rc, clock, _, _ = make(linear_speed_mps=0.4, max_linear_accel_mps2=1.0)
    rc.apply_gesture('GO', 'GO')  # published at once: one period's ramp
    clock.now += 5.0  # long gap between ticks, gesture still fresh
    rc.apply_gesture('GO', 'GO')
    # After the gap the ramp advances by one period (0.05 m/s more), not by 5 s.
    assert rc.publish_once_in_cmd_vel().linear_mps == pytest.approx(0.10)


def test_angular_acceleration_is_limited():
    rc, clock, _, _ = make(angular_speed_radps=0.5, max_angular_accel_radps2=2.0)
    out = run(rc, clock, 0.1, feed=lambda: rc.apply_gesture('LEFT', 'LEFT'))
    assert out[0].angular_radps == pytest.approx(0.1)


def test_stop_is_not_ramped():
    rc, clock, _, _ = make(linear_speed_mps=0.4, max_linear_accel_mps2=0.5)
    run(rc, clock, 2.0, feed=lambda: rc.apply_gesture('GO', 'GO'))
    rc.apply_gesture('STOP', 'STOP')
    assert rc.publish_once_in_cmd_vel() == ZERO


def test_command_beyond_limit_is_clamped_and_warned():
    rc, clock, _, warnings = make(max_linear_mps=0.5, max_angular_radps=1.0)
    rc.command(3.0, -7.0)
    out = run(rc, clock, 0.1, feed=lambda: rc.command(3.0, -7.0))
    assert out[-1] == Velocity(0.5, -1.0)
    assert any('beyond limit' in w for w in warnings)


@pytest.mark.parametrize('bad', [float('nan'), float('inf'), 'fast', None])
def test_command_not_a_number_is_replaced_by_zero(bad):
    rc, clock, published, warnings = make()
    run(rc, clock, 0.2, feed=lambda: rc.command(bad, 0.2))
    assert published[-1] == Velocity(0.0, 0.2)
    assert any('not a finite number' in w for w in warnings)


def test_shutdown_publishes_zero_and_ignores_later_gestures():
    rc, clock, published, _ = make()
    run(rc, clock, 0.5, feed=lambda: rc.apply_gesture('GO', 'GO'))
    rc.shutdown()
    assert published[-1] == ZERO
    n = len(published)
    out = run(rc, clock, 0.5, feed=lambda: rc.apply_gesture('GO', 'GO'))
    rc.move_straight()
    assert out == [None] * len(out) and all(v == ZERO for v in published[n:])


def test_concurrent_gestures_and_ticks_do_not_break():
    rc, clock, published, _ = make()
    stop = threading.Event()

    def gestures():
        while not stop.is_set():
            rc.apply_gesture('GO', 'GO')
    thread = threading.Thread(target=gestures)
    thread.start()
    try:
        for _ in range(2000):
            rc.publish_once_in_cmd_vel()
    finally:
        stop.set()
        thread.join()
    assert published and all(v in (Velocity(0.1, 0.0), ZERO) for v in published)


@pytest.mark.parametrize('kwargs, message', [
    ({'linear_speed_mps': 0.0}, 'linear_speed_mps must be a positive'),
    ({'linear_speed_mps': 1.0, 'max_linear_mps': 0.5}, 'exceeds max_linear_mps'),
    ({'angular_speed_radps': math.nan}, 'angular_speed_radps must be a positive'),
    ({'stop_repeats': 0}, 'stop_repeats must be >= 1')])
def test_constructor_refuses_bad_settings(kwargs, message):
    with pytest.raises(ValueError, match=message):
        RobotControl(lambda v: None, **kwargs)


# --- node parameters -----------------------------------------------------------------------------

def lookup_from(params):
    return lambda name: params.get(name, MISSING)


def test_config_defaults_both_topics():
    config = robot_control_config(lookup_from({}))
    assert config.cmd_vel_topics == ('cmd_vel', '/summit_xl_control/cmd_vel')
    assert (config.linear_speed_mps, config.angular_speed_radps, config.timeout_s) == (0.1, 0.1, 0.5)


@pytest.mark.parametrize('params, name', [
    ({'cmd_vel_topics': []}, 'cmd_vel_topics'), ({'cmd_vel_topics': ['ok', '']}, 'cmd_vel_topics'),
    ({'cmd_vel_topics': 5}, 'cmd_vel_topics'), ({'timeout_s': 'soon'}, 'timeout_s'),
    ({'timeout_s': 0}, 'timeout_s'), ({'rate_hz': -1}, 'rate_hz'),
    ({'linear_speed_mps': 0.9}, 'linear_speed_mps'), ({'stop_repeats': 1.5}, 'stop_repeats'),
    ({'max_angular_accel_radps2': 0}, 'max_angular_accel_radps2')])
def test_config_errors_name_the_parameter(params, name):
    with pytest.raises(ParameterError, match='parameter %s ' % name):
        robot_control_config(lookup_from(params))


def test_config_comma_string_topics():
    config = robot_control_config(lookup_from({'cmd_vel_topics': 'a, b'}))
    assert config.cmd_vel_topics == ('a', 'b')
