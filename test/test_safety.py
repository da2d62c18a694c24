"""The one safety layer (sk_tracking.control.safety): limits, guards, clocks that stall or go back."""

import math

import pytest

from sk_tracking.control import limits as robot_limits
from sk_tracking.control.guards import TargetGuard, VelocityGuard
from sk_tracking.control.safety import (DEVICE_LIMITS, Periodic, SafetyError, TIMING_LIMITS,
                                        check_bounded, effective_stamp, guard_settings, joint_limits_setting, speed_parameter,
                                        speed_setting, timing_parameters)
from sk_tracking.control.watchdog import BACKWARD_TOLERANCE_S, Watchdog
from sk_tracking.core.params import MISSING, ParameterError, Params


class Clock:
    def __init__(self, t=100.0):
        self.t = t

    def __call__(self):
        return self.t


def make_guard(timeout_s=0.5, rate_hz=20.0, stop_repeats=3, sync_timeout_s=2.0, limits=(1.0, 2.0), **kwargs):
    clock, wall = Clock(), Clock(1000.0)
    out = []
    guard = VelocityGuard(out.append, limits, timeout_s=timeout_s, rate_hz=rate_hz, stop_repeats=stop_repeats,
                          sync_timeout_s=sync_timeout_s, clock=clock, wall_clock=wall, **kwargs)
    return guard, out, clock, wall


def run(guard, clock, wall, seconds, step_s=0.01):
    """Ticks ``guard`` as GuardLoop does, ``seconds`` on both clocks."""
    for _ in range(int(round(seconds / step_s))):
        clock.t += step_s
        wall.t += step_s
        guard.tick()
        guard.check_backstop()


def params(**values):
    return Params(lambda name: values.get(name, MISSING))


# --- the limits tables --------------------------------------------------------------------

def test_robot_control_limits_are_the_safety_layers():
    assert robot_limits.LIMITS['max_linear_mps'] == (0.0, DEVICE_LIMITS['base']['linear_mps'])
    assert robot_limits.LIMITS['max_angular_radps'] == (0.0, DEVICE_LIMITS['base']['angular_radps'])
    for name in ('timeout_s', 'rate_hz', 'stop_repeats', 'sync_timeout_s'):
        assert robot_limits.LIMITS[name] == TIMING_LIMITS[name]


@pytest.mark.parametrize('value, words', [(float('inf'), 'finite'), (float('nan'), 'finite'), (-1.0, 'in (0'),
                                          (0.0, 'in (0'), (3.5, 'in (0'), ('fast', 'finite'), (True, 'finite')])
def test_a_bounded_number_refuses_infinity_nan_negative_zero_and_past_its_maximum(value, words):
    with pytest.raises(SafetyError, match='parameter sway_speed_mps must be') as err:
        check_bounded('sway_speed_mps', value, 0.0, 3.0)
    assert words in str(err.value)


def test_speed_setting_is_bounded_by_its_devices_hard_maximum():
    assert speed_setting(params(velocity_speed=2.0), 'velocity_speed', 0.3, 'rccar', 'linear_mps') == 2.0
    with pytest.raises(SafetyError, match='velocity_speed must be <= 2, got 2.5'):
        speed_setting(params(velocity_speed=2.5), 'velocity_speed', 0.3, 'rccar', 'linear_mps')
    with pytest.raises(SafetyError, match='max_linear_mps must be <= 2, got 1e\\+09'):
        speed_setting(params(max_linear_mps=1e9), 'max_linear_mps', 1.0, 'drone', 'linear_mps')


@pytest.mark.parametrize('name, value', [('timeout_s', float('inf')), ('timeout_s', 1e6), ('timeout_s', -1),
                                         ('rate_hz', 0.5), ('rate_hz', float('nan')), ('stop_repeats', 2.5),
                                         ('stop_repeats', 100), ('sync_timeout_s', float('inf'))])
def test_guard_settings_name_the_bad_timing_parameter(name, value):
    with pytest.raises(SafetyError, match='parameter %s must be' % name):
        guard_settings(params(**{name: value}))


def test_guard_settings_take_a_movers_defaults_and_prefix():
    assert guard_settings(params(), {'timeout_s': 1.0}) == {'timeout_s': 1.0, 'rate_hz': 20.0, 'stop_repeats': 3,
                                                            'sync_timeout_s': 2.0}
    with pytest.raises(SafetyError, match='parameter base_timeout_s must be'):
        guard_settings(params(base_timeout_s=9.0), prefix='base_')


def test_the_timing_declaration_is_bounded_by_the_timing_limits_with_a_movers_defaults():
    declaration = timing_parameters({'timeout_s': 1.0}, prefix='base_')
    assert declaration.names() == ('base_timeout_s', 'base_rate_hz', 'base_stop_repeats', 'base_sync_timeout_s')
    for name, (low, high) in TIMING_LIMITS.items():
        p = declaration['base_' + name]
        assert (p.minimum, p.maximum, p.above) == (low, high, low == 0) and p.doc
    assert declaration['base_timeout_s'].default == 1.0 and declaration['base_stop_repeats'].kind == 'integer'
    with pytest.raises(ParameterError, match='parameter base_timeout_s must be > 0, got 0'):
        declaration.read(lambda name: 0.0 if name == 'base_timeout_s' else MISSING)


def test_a_declared_speed_is_bounded_by_its_devices_hard_maximum():
    p = speed_parameter('yaw_speed', 0.5, 'gimbal', 'angular_radps', 'yaw rate', 'rad/s')
    assert (p.minimum, p.maximum, p.above) == (0.0, DEVICE_LIMITS['gimbal']['angular_radps'], True)
    with pytest.raises(SafetyError, match='no hard limit linear_mps for a gimbal'):
        speed_parameter('v', 0.5, 'gimbal', 'linear_mps', 'v')


def test_joint_limits_stay_within_the_devices_reach_and_in_order():
    assert joint_limits_setting(params(), (('pan_min', -1.0), ('pan_max', 1.0)), 'pan_tilt') == (-1.0, 1.0)
    with pytest.raises(SafetyError, match='parameter pan_max must be <= 3.14159, got 4'):
        joint_limits_setting(params(pan_max=4.0), (('pan_min', -1.0), ('pan_max', 1.0)), 'pan_tilt')
    with pytest.raises(SafetyError, match='parameter pan_min must be < pan_max'):
        joint_limits_setting(params(pan_min=1.0), (('pan_min', -1.0), ('pan_max', 1.0)), 'pan_tilt')


# --- time -----------------------------------------------------------------------------------

def test_a_stamp_in_the_future_counts_as_now():
    assert effective_stamp(3600.0 + 10.0, 10.0) == 10.0
    assert effective_stamp(10.1, 10.0) == 10.1  # within the tolerance: the frame's own time
    assert effective_stamp(9.0, 10.0) == 9.0
    assert effective_stamp(0.0, 10.0) == 10.0  # no stamp
    assert effective_stamp(float('nan'), 10.0) == 10.0


def test_the_watchdog_expires_when_the_clock_goes_back():
    clock = Clock(50.0)
    dog = Watchdog(0.5, clock)
    dog.feed()
    clock.t = 50.0 - BACKWARD_TOLERANCE_S / 2
    assert not dog.expired() and not dog.went_back()
    clock.t = 10.0
    assert dog.expired() and dog.went_back()


def test_periodic_restarts_when_the_clock_goes_back():
    window = Periodic(0.5)
    assert not window.due(10.0)
    assert not window.due(10.4)
    assert window.due(10.5)
    assert not window.due(2.0)  # went back: a new period starts at 2.0 ...
    assert window.due(2.5)  # ... not at 11.0


# --- the velocity guard ------------------------------------------------------------------------

def test_silent_before_the_first_motion():
    guard, out, clock, wall = make_guard()
    run(guard, clock, wall, 1.0)
    assert out == []


def test_a_command_goes_out_at_once_and_repeats_at_the_rate_while_fed():
    guard, out, clock, wall = make_guard(rate_hz=10.0)
    guard.command((0.5, 0.0))
    assert out == [(0.5, 0.0)]
    for _ in range(10):  # 1 s of input at 10 Hz
        run(guard, clock, wall, 0.1)
        guard.command((0.5, 0.0))
    assert 10 <= len(out) <= 12
    assert all(v == (0.5, 0.0) for v in out)


def test_the_watchdog_stops_and_the_zeros_repeat_then_silence():
    guard, out, clock, wall = make_guard(timeout_s=0.5, stop_repeats=3)
    guard.command((0.5, 0.0))
    run(guard, clock, wall, 0.4)
    assert out[-1] == (0.5, 0.0)
    run(guard, clock, wall, 0.2)
    assert out[-1] == (0.0, 0.0)
    assert guard.stop_reason == 'no input for 0.50 s'
    run(guard, clock, wall, 1.0)
    assert out.count((0.0, 0.0)) == 3
    n = len(out)
    run(guard, clock, wall, 1.0)
    assert len(out) == n  # silent after its zeros


def test_the_rate_cap_holds_a_flood_of_changes():
    guard, out, clock, wall = make_guard(rate_hz=20.0)
    for i in range(1000):  # 1 kHz of alternating commands for 1 s
        clock.t += 0.001
        wall.t += 0.001
        guard.command((0.5, 0.0) if i % 2 else (0.0, 1.0))
        guard.tick()
    assert len(out) <= 20 + 2


def test_every_axis_is_clamped_to_its_limit_and_a_non_finite_command_is_a_zero():
    warnings = []
    guard, out, clock, wall = make_guard(limits=(1.0, 2.0), warn=warnings.append)
    guard.command((5.0, -9.0))
    assert out[-1] == (1.0, -2.0)
    run(guard, clock, wall, 0.1)
    guard.command((float('inf'), 0.0))
    assert out[-1] == (0.0, 0.0) and guard.target == (0.0, 0.0)
    assert any('non-finite' in w for w in warnings)


def test_a_stalled_clock_is_stopped_by_the_wall_clock_backstop():
    guard, out, clock, wall = make_guard(timeout_s=0.5, sync_timeout_s=2.0)
    guard.command((0.5, 0.0))
    for _ in range(300):  # /clock stands still, the wall clock runs: 3 s
        wall.t += 0.01
        guard.tick()
        guard.check_backstop()
        if out[-1] == (0.0, 0.0):
            break
    assert out[-1] == (0.0, 0.0)
    assert 1.99 <= wall.t - 1000.0 <= 2.1
    assert guard.stop_reason == 'no input for 2.0 s of wall time'


def test_a_clock_that_goes_back_stops_and_the_rate_cap_counts_from_the_new_time():
    guard, out, clock, wall = make_guard(timeout_s=0.5, rate_hz=20.0)
    guard.command((0.5, 0.0))
    run(guard, clock, wall, 0.2)
    clock.t -= 60.0  # a bag looped
    guard.tick()
    assert out[-1] == (0.0, 0.0)
    assert guard.stop_reason == 'the clock went back'
    # Input again at the new time: it drives at once, not 60 s later.
    n = len(out)
    run(guard, clock, wall, 0.1)
    guard.command((0.5, 0.0))
    run(guard, clock, wall, 0.2)
    guard.command((0.5, 0.0))
    assert out[-1] == (0.5, 0.0) and len(out) > n + 2


def test_shutdown_sends_one_zero_and_nothing_moves_after_it():
    guard, out, clock, wall = make_guard()
    guard.command((0.5, 0.0))
    guard.shutdown()
    assert out[-1] == (0.0, 0.0)
    guard.command((0.5, 0.0))
    run(guard, clock, wall, 1.0)
    assert out[-1] == (0.0, 0.0) and guard.stop_reason == 'shutdown'


def test_the_ramp_limits_the_change_per_second_and_the_stop_is_not_ramped():
    guard, out, clock, wall = make_guard(rate_hz=10.0, accel_limits=(1.0, 1.0))
    guard.command((0.5, 0.0))
    assert out[-1] == pytest.approx((0.1, 0.0))
    for _ in range(3):
        run(guard, clock, wall, 0.1)
        guard.command((0.5, 0.0))
    assert out[-1][0] == pytest.approx(0.4)
    run(guard, clock, wall, 0.1)
    guard.command((0.0, 0.0))
    assert out[-1] == (0.0, 0.0)


def test_fresh_follows_both_clocks():
    guard, out, clock, wall = make_guard(timeout_s=0.5, sync_timeout_s=2.0)
    assert not guard.fresh()
    guard.feed()
    assert guard.fresh()
    wall.t += 2.5
    assert not guard.fresh()  # the clock stood still, the wall clock did not
    guard.feed()
    clock.t -= 30.0
    assert not guard.fresh()


# --- the target guard ----------------------------------------------------------------------------

def test_targets_are_clamped_and_never_faster_than_the_joint_speed():
    clock = Clock(0.0)
    guard = TargetGuard([(-1.0, 1.0), (-0.5, 0.5)], 2.0, clock=clock, wall_clock=Clock())
    assert guard.limit((5.0, -5.0)) == (1.0, -0.5)  # the first target: clamped only
    clock.t += 0.1
    assert guard.limit((-1.0, 0.5)) == pytest.approx((0.8, -0.3))  # 2 rad/s x 0.1 s
    assert guard.limit((0.0, float('nan'))) is None
    clock.t -= 10.0  # the clock went back: no jump
    assert guard.limit((-1.0, 0.5)) == pytest.approx((0.8, -0.3))


def test_a_trajectory_is_stretched_to_the_joint_speed():
    guard = TargetGuard([(-math.pi, math.pi)] * 2, 1.0, clock=Clock(), wall_clock=Clock())
    assert guard.move_time_s((0.0, 0.0), (0.5, 0.0), 1.5) == 1.5
    assert guard.move_time_s((0.0, 0.0), (3.0, -1.0), 1.5) == pytest.approx(3.0)


def test_target_guard_fresh_and_shutdown():
    clock, wall = Clock(0.0), Clock(0.0)
    guard = TargetGuard([(-1.0, 1.0)], 1.0, timeout_s=0.5, sync_timeout_s=1.0, clock=clock, wall_clock=wall)
    assert not guard.fresh()
    guard.feed()
    assert guard.fresh()
    wall.t += 1.5
    assert not guard.fresh()
    guard.shutdown()
    assert guard.limit((0.5,)) is None


def test_target_guard_refuses_bad_bounds():
    with pytest.raises(SafetyError, match='lower < upper'):
        TargetGuard([(1.0, -1.0)], 1.0)
    with pytest.raises(SafetyError, match='max_speed_radps must be'):
        TargetGuard([(-1.0, 1.0)], float('inf'))
