"""RobotControl.tune: speeds and limits change live, never above the configured maxima; NaN,
inf, 0 and unknown names are refused without changing anything."""

import inspect
import math

import pytest

from sk_tracking.control.limits import TUNABLE, tuned_values
from sk_tracking.control.robot_control import RobotControl
from sk_tracking.control.robot_control_config import ROBOT_CONTROL_PARAMETERS
from sk_tracking.core.tuning import TuningError


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def make(**kwargs):
    clock = FakeClock()
    published, warnings = [], []
    kwargs.setdefault('max_linear_accel_mps2', 5.0)
    kwargs.setdefault('max_angular_accel_radps2', 20.0)
    rc = RobotControl(published.append, clock=clock, wall_clock=clock, warn=warnings.append, **kwargs)
    return rc, clock, published, warnings


def drive(rc, clock, action='GO', seconds=0.5):
    """Gestures and ticks at 20 Hz for ``seconds``; the last Twist published."""
    out = None
    for _ in range(int(seconds * 20)):
        clock.now += 0.05
        rc.apply_gesture(action, action)
        out = rc.publish_once_in_cmd_vel() or out
    return out


def test_a_lower_speed_takes_effect_while_driving():
    rc, clock, published, _ = make(linear_speed_mps=0.4, max_linear_mps=0.5)
    assert drive(rc, clock).linear_mps == pytest.approx(0.4)
    assert rc.tune(linear_speed_mps=0.2)['linear_speed_mps'] == 0.2
    clock.now += 0.05
    # The motion in force follows without a new gesture.
    assert rc.publish_once_in_cmd_vel().linear_mps == pytest.approx(0.2)
    assert drive(rc, clock).linear_mps == pytest.approx(0.2)


def test_a_speed_above_the_limit_in_force_is_clamped_and_reported():
    rc, clock, _, warnings = make(linear_speed_mps=0.1, max_linear_mps=0.5)
    values = rc.tune(linear_speed_mps=2.0)
    assert values['linear_speed_mps'] == 0.5
    assert drive(rc, clock).linear_mps == pytest.approx(0.5)
    assert warnings == ['linear_speed_mps 2 is above its maximum: 0.5 in force']


def test_a_limit_never_goes_above_its_configured_maximum():
    rc, clock, _, warnings = make(linear_speed_mps=0.3, max_linear_mps=0.5, angular_speed_radps=0.5,
                                  max_angular_radps=1.0)
    values = rc.tune(max_linear_mps=3.0, max_angular_radps=4.0, linear_speed_mps=3.0, angular_speed_radps=4.0)
    assert (values['max_linear_mps'], values['max_angular_radps']) == (0.5, 1.0)
    assert (values['linear_speed_mps'], values['angular_speed_radps']) == (0.5, 1.0)
    assert drive(rc, clock).linear_mps == pytest.approx(0.5)
    assert drive(rc, clock, 'LEFT').angular_radps == pytest.approx(1.0)
    assert any('max_linear_mps 3 is above its maximum: 0.5' in w for w in warnings)


def test_a_lowered_limit_can_be_raised_back_to_the_configured_maximum_and_no_further():
    rc, _, _, _ = make(max_linear_mps=0.5)
    assert rc.tune(max_linear_mps=0.2)['max_linear_mps'] == 0.2
    assert rc.tune(max_linear_mps=0.4)['max_linear_mps'] == 0.4
    assert rc.tune(max_linear_mps=0.9)['max_linear_mps'] == 0.5
    assert rc.ceilings['max_linear_mps'] == 0.5


def test_a_limit_lowered_below_the_speed_lowers_the_speed_and_the_twist_at_once():
    rc, clock, _, _ = make(linear_speed_mps=0.4, max_linear_mps=0.5)
    drive(rc, clock)
    values = rc.tune(max_linear_mps=0.15)
    assert values['linear_speed_mps'] == 0.15
    clock.now += 0.05
    assert rc.publish_once_in_cmd_vel().linear_mps == pytest.approx(0.15)


def test_a_lower_acceleration_limit_ramps_the_next_start():
    rc, clock, _, _ = make(linear_speed_mps=0.5, max_linear_mps=0.5, max_linear_accel_mps2=5.0)
    assert rc.tune(max_linear_accel_mps2=1.0)['max_linear_accel_mps2'] == 1.0
    clock.now += 0.05
    rc.apply_gesture('GO', 'GO')
    assert rc.publish_once_in_cmd_vel().linear_mps == pytest.approx(0.05)  # 1 m/s^2 for one 50 ms period
    assert rc.tune(max_linear_accel_mps2=50.0)['max_linear_accel_mps2'] == 5.0  # the configured value


@pytest.mark.parametrize('value', [math.nan, math.inf, -math.inf, 0, -0.1, 'fast', None, True, 10 ** 400])
def test_values_that_are_not_finite_positive_numbers_are_refused_and_nothing_changes(value):
    rc, clock, _, _ = make(linear_speed_mps=0.3, max_linear_mps=0.5)
    before = {t.name: t.value for t in rc.tunables()}
    with pytest.raises(TuningError, match='linear_speed_mps|max_linear_mps'):
        rc.tune(max_linear_mps=0.2, linear_speed_mps=value)
    assert {t.name: t.value for t in rc.tunables()} == before
    assert drive(rc, clock).linear_mps == pytest.approx(0.3)


def test_unknown_and_unsafe_names_are_refused():
    rc, _, _, _ = make()
    for name in ('timeout_s', 'rate_hz', 'linear_speed'):
        with pytest.raises(TuningError, match='cannot be tuned'):
            rc.tune(**{name: 0.1})


def test_tunables_show_the_values_in_force_and_the_configured_maxima():
    rc, _, _, _ = make(linear_speed_mps=0.3, max_linear_mps=0.5, max_angular_radps=1.0,
                       max_linear_accel_mps2=2.0, max_angular_accel_radps2=6.0)
    rc.tune(max_linear_mps=0.4)
    by_name = {t.name: t for t in rc.tunables()}
    assert set(by_name) == set(TUNABLE)
    assert (by_name['max_linear_mps'].value, by_name['max_linear_mps'].maximum) == (0.4, 0.5)
    assert by_name['linear_speed_mps'].maximum == 0.5  # the speed's bound: its limit's configured value
    assert by_name['max_angular_accel_radps2'].maximum == 6.0
    assert all(t.kind == 'double' and t.minimum == 0.0 and t.description for t in by_name.values())


def test_the_tunables_are_the_declarations_live_parameters_bounded_by_the_robots_own_limits():
    # One source of truth: what rqt_reconfigure shows is the declaration's tunable
    # parameters with their docs; only the maxima come from the robot (the values it started with).
    assert ROBOT_CONTROL_PARAMETERS.tunable_names() == TUNABLE
    rc, _, _, _ = make(max_linear_mps=0.5, max_angular_radps=1.5, max_linear_accel_mps2=2.0, max_angular_accel_radps2=6.0)
    for t in rc.tunables():
        declared = ROBOT_CONTROL_PARAMETERS[t.name]
        assert t.description == declared.doc
        assert t.minimum == declared.minimum
        assert t.maximum < declared.maximum  # the robot's own limit, not the hard bound
    assert {t.name: t.maximum for t in rc.tunables()}['angular_speed_radps'] == 1.5


def test_the_constructors_defaults_are_the_declared_ones():
    # A library user gets the node's defaults: they are written once, in the declaration.
    shared = [(name, p.default) for name, p in inspect.signature(RobotControl).parameters.items()
              if name in ROBOT_CONTROL_PARAMETERS]
    assert len(shared) == 10
    assert shared == [(name, ROBOT_CONTROL_PARAMETERS.default(name)) for name, _ in shared]


def test_tuned_values_clamps_and_reports_each_clamp():
    current = {'linear_speed_mps': 0.1, 'angular_speed_radps': 0.1, 'max_linear_mps': 0.5,
               'max_angular_radps': 1.0, 'max_linear_accel_mps2': 0.5, 'max_angular_accel_radps2': 1.0}
    ceilings = {name: current[name] for name in current if name.startswith('max_')}
    values, clamped = tuned_values(current, ceilings, {'max_linear_mps': 0.7, 'angular_speed_radps': 0.5})
    assert values['max_linear_mps'] == 0.5 and values['angular_speed_radps'] == 0.5
    assert clamped == {'max_linear_mps': (0.7, 0.5)}
