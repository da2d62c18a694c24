"""RobotControl: the report's API with REP 103 signs, the watchdog, limits and stop rules."""

import math
import threading

import pytest

from sk_tracking.control.limits import LIMITS
from sk_tracking.control.robot_control import ZERO, RobotControl, Velocity
from sk_tracking.control.robot_control_config import robot_control_config
from sk_tracking.control.watchdog import Watchdog
from sk_tracking.core.params import MISSING, ParameterError


class FakeClock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def make(**kwargs):
    clock = FakeClock()
    published, warnings = [], []
    # The highest ramp limits: no visible ramp at these speeds unless a test wants one.
    kwargs.setdefault('max_linear_accel_mps2', LIMITS['max_linear_accel_mps2'][1])
    kwargs.setdefault('max_angular_accel_radps2', LIMITS['max_angular_accel_radps2'][1])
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
    # One Twist at once when GO arrives (that tick has nothing more to send), then one per tick.
    assert len(published) == 20 and all(v == Velocity(0.1, 0.0) for v in published)


def test_a_changed_command_is_published_at_once_not_at_the_next_tick():
    rc, clock, published, _ = make()
    rc.apply_gesture('GO', 'GO')
    assert published == [Velocity(0.1, 0.0)]
    clock.now += 0.05
    rc.apply_gesture('GO', 'GO')  # the same command: waits for the tick
    assert len(published) == 1
    rc.apply_gesture('', '')      # nobody: the stop goes out immediately
    assert published[-1] == ZERO and len(published) == 2


def test_a_change_within_a_period_of_the_last_twist_goes_out_when_the_period_ends():
    rc, clock, published, _ = make(rate_hz=20.0, angular_speed_radps=0.2)
    rc.apply_gesture('GO', 'GO')
    clock.now += 0.02
    rc.apply_gesture('LEFT', 'LEFT')  # 20 ms after the last Twist: the rate limit holds it
    assert published == [Velocity(0.1, 0.0)]
    assert rc.publish_once_in_cmd_vel() == Velocity(0.1, 0.0)  # the command still in force
    assert published == [Velocity(0.1, 0.0)]
    assert rc.seconds_to_next_tick() == pytest.approx(0.03)
    clock.now += 0.03
    assert rc.publish_once_in_cmd_vel() == Velocity(0.0, 0.2) and published[-1] == Velocity(0.0, 0.2)


def test_a_stop_while_moving_goes_out_at_once_even_within_a_period():
    rc, clock, published, _ = make(rate_hz=20.0)
    rc.apply_gesture('GO', 'GO')
    clock.now += 0.01
    rc.apply_gesture('', '')  # nobody: 10 ms after the last Twist, and still at once
    assert published == [Velocity(0.1, 0.0), ZERO]
    assert rc.seconds_to_next_tick() == pytest.approx(0.05)  # the zero repeats follow a period later


def test_a_second_stop_within_a_second_waits_for_the_period():
    rc, clock, published, _ = make(rate_hz=20.0)
    rc.apply_gesture('GO', 'GO')
    clock.now += 0.01
    rc.apply_gesture('STOP', 'STOP')
    clock.now += 0.05
    rc.apply_gesture('GO', 'GO')
    clock.now += 0.01
    rc.apply_gesture('STOP', 'STOP')  # 0.06 s after the first urgent stop: rate-limited
    assert published == [Velocity(0.1, 0.0), ZERO, Velocity(0.1, 0.0)]
    clock.now += 0.04
    assert rc.publish_once_in_cmd_vel() == ZERO
    clock.now += 1.0
    rc.apply_gesture('GO', 'GO')
    clock.now += 0.01
    rc.apply_gesture('STOP', 'STOP')  # a second later: at once again
    assert published[-2:] == [Velocity(0.1, 0.0), ZERO]


def test_gestures_alternating_at_1khz_give_at_most_rate_hz_twists():
    rc, clock, published, _ = make(rate_hz=20.0)
    for i in range(2000):  # 2 s of GO / STOP alternating every millisecond, ticks as the node does
        clock.now += 0.001
        rc.apply_gesture('GO', 'GO' if i % 2 else 'STOP')
        if rc.seconds_to_next_tick() == 0:
            rc.publish_once_in_cmd_vel()
    # rate_hz a second, plus at most one stop a second that skipped the wait.
    assert 38 <= len(published) <= 2 * (20 + 1) + 1, len(published)


def test_next_tick_is_the_watchdog_expiry_when_that_comes_first():
    rc, clock, _, _ = make(timeout_s=0.1, rate_hz=1.0)
    rc.apply_gesture('GO', 'GO')
    assert rc.seconds_to_next_tick() == pytest.approx(0.1)
    clock.now += 0.1 + 1e-6
    assert rc.seconds_to_next_tick() == 0.0
    clock.now += 0.9
    assert rc.publish_once_in_cmd_vel() == ZERO and rc.stop_reason == 'no gesture for 0.10 s'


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
    clock.now += 0.05
    rc.apply_gesture(name, action)
    assert published[-1] == ZERO
    assert rc.stop_reason == reason


def test_unknown_action_stops_and_warns():
    rc, clock, published, warnings = make()
    run(rc, clock, 0.5, feed=lambda: rc.apply_gesture('GO', 'GO'))
    clock.now += 0.05
    rc.apply_gesture('GO', 'WARP')
    assert published[-1] == ZERO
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


def test_a_replay_played_again_stops_at_the_jump_and_drives_on_the_new_timeline():
    """Video time, as the node runs it: each gesture acted and ticked at its own stamp.
    A second ``rosbag play --clock`` of the same bag starts the stamps over."""
    published = []
    rc = RobotControl(published.append, linear_speed_mps=0.5, max_linear_mps=1.0, max_linear_accel_mps2=2.0,
                      clock=lambda: 0.0, wall_clock=lambda: 0.0)

    def play(n_frames):
        commands = []
        for k in range(n_frames):
            stamp_s = 1.0 + k / 30.0
            rc.apply_gesture('UP', 'GO', now=stamp_s)
            commands.append(rc.publish_once_in_cmd_vel(stamp_s))
        return commands
    assert play(90)[-1] == Velocity(0.5, 0.0)
    again = play(90)
    assert again[0] == ZERO and rc.stop_reason == 'the clock went back'
    moving = [k for k, v in enumerate(again) if v is not None and v.linear_mps > 0]
    assert moving and moving[0] <= 3, 'drives again within a few frames of the new timeline: %s' % again[:6]
    assert again[-1] == Velocity(0.5, 0.0)


def test_explicit_api_call_is_also_watched():
    rc, clock, _, _ = make(timeout_s=0.5)
    rc.move_straight()
    out = run(rc, clock, 1.0)
    assert out[-1] is None and ZERO in out


# --- limits ------------------------------------------------------------------------------------

def test_acceleration_is_limited():
    rc, clock, published, _ = make(linear_speed_mps=0.4, max_linear_accel_mps2=1.0)
    run(rc, clock, 1.0, feed=lambda: rc.apply_gesture('GO', 'GO'))
    speeds = [v.linear_mps for v in published]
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
    rc, clock, published, _ = make(angular_speed_radps=0.5, max_angular_accel_radps2=2.0)
    run(rc, clock, 0.1, feed=lambda: rc.apply_gesture('LEFT', 'LEFT'))
    assert published[0].angular_radps == pytest.approx(0.1)


def test_stop_is_not_ramped():
    rc, clock, published, _ = make(linear_speed_mps=0.4, max_linear_accel_mps2=0.5)
    run(rc, clock, 2.0, feed=lambda: rc.apply_gesture('GO', 'GO'))
    clock.now += 0.05
    rc.apply_gesture('STOP', 'STOP')
    assert published[-1] == ZERO


def test_linear_output_is_clamped_to_its_limit_even_if_the_speed_changes_later():
    rc, clock, published, _ = make(max_linear_mps=0.5)
    rc.linear_speed_mps = 3.0  # past the construction check
    run(rc, clock, 0.5, feed=lambda: rc.apply_gesture('GO', 'GO'))
    assert published[-1] == Velocity(0.5, 0.0)
    assert max(abs(v.linear_mps) for v in published) == 0.5


def test_angular_output_is_clamped_to_its_limit_even_if_the_speed_changes_later():
    rc, clock, published, _ = make(max_angular_radps=1.0)
    rc.angular_speed_radps = 4.0
    run(rc, clock, 0.5, feed=lambda: rc.apply_gesture('RIGHT', 'RIGHT'))
    assert published[-1] == Velocity(0.0, -1.0)
    assert max(abs(v.angular_radps) for v in published) == 1.0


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
    ({'linear_speed_mps': 0.0}, r'linear_speed_mps must be in \(0, 3\], got 0'),
    ({'linear_speed_mps': 1.0, 'max_linear_mps': 0.5}, 'exceeds max_linear_mps'),
    ({'angular_speed_radps': math.nan}, 'angular_speed_radps must be a finite number, got nan'),
    ({'stop_repeats': 0}, r'stop_repeats must be in \[1, 20\], got 0'),
    ({'stop_repeats': 2.5}, 'stop_repeats must be a whole number'),
    ({'timeout_s': math.inf}, 'timeout_s must be a finite number, got inf'),
    ({'timeout_s': 30}, r'timeout_s must be in \(0, 2\], got 30'),
    ({'rate_hz': 1000}, r'rate_hz must be in \[1, 100\], got 1000'),
    ({'rate_hz': 0.5}, r'rate_hz must be in \[1, 100\], got 0.5'),
    ({'max_linear_mps': 3.5}, r'max_linear_mps must be in \(0, 3\]'),
    ({'max_angular_radps': 5}, r'max_angular_radps must be in \(0, 4\]'),
    ({'max_linear_accel_mps2': math.inf}, 'max_linear_accel_mps2 must be a finite number'),
    ({'max_angular_accel_radps2': 25}, r'max_angular_accel_radps2 must be in \(0, 20\]'),
    ({'timeout_s': True}, 'timeout_s must be a finite number, got True')])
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


def test_config_gesture_queue_is_a_replays_under_sim_time_unless_set():
    assert robot_control_config(lookup_from({})).queue_size == 10
    assert robot_control_config(lookup_from({}), sim_time=True).queue_size == 100  # every gesture of a bag
    assert robot_control_config(lookup_from({'queue_size': 5}), sim_time=True).queue_size == 5
    with pytest.raises(ParameterError, match='parameter queue_size must be a whole number <= 1000'):
        robot_control_config(lookup_from({'queue_size': 1001}), sim_time=True)


def test_config_comma_string_topics():
    config = robot_control_config(lookup_from({'cmd_vel_topics': 'a, b'}))
    assert config.cmd_vel_topics == ('a', 'b')


# --- issue #17: no configuration switches a safety limit off -------------------------------

@pytest.mark.parametrize('name, value, text', [
    ('timeout_s', math.inf, 'parameter timeout_s must be a finite number, got inf'),
    ('timeout_s', 30, 'parameter timeout_s must be <= 2, got 30'),
    ('timeout_s', math.nan, 'parameter timeout_s must be a number, got NaN'),
    ('rate_hz', math.inf, 'parameter rate_hz must be a finite number, got inf'),
    ('rate_hz', 1000, 'parameter rate_hz must be <= 100, got 1000'),
    ('rate_hz', 0.5, 'parameter rate_hz must be >= 1, got 0.5'),
    ('max_linear_accel_mps2', math.inf, 'parameter max_linear_accel_mps2 must be a finite number, got inf'),
    ('max_angular_accel_radps2', 1e9, 'parameter max_angular_accel_radps2 must be <= 20'),
    ('max_linear_mps', 10, 'parameter max_linear_mps must be <= 3, got 10'),
    ('max_angular_radps', math.inf, 'parameter max_angular_radps must be a finite number, got inf'),
    ('linear_speed_mps', 5, 'parameter linear_speed_mps must be <= 3, got 5'),
    ('stop_repeats', math.inf, 'parameter stop_repeats must be a whole number, got inf'),
    ('stop_repeats', math.nan, 'parameter stop_repeats must be a whole number, got nan'),
    ('stop_repeats', 10 ** 6, 'parameter stop_repeats must be a whole number <= 20, got 1000000'),
    ('stop_repeats', True, 'parameter stop_repeats must be a whole number, got True'),
    ('rate_hz', 10 ** 400, 'parameter rate_hz must be a number, got 1000000000')])
def test_config_beyond_a_hard_bound_is_refused_naming_it(name, value, text):
    with pytest.raises(ParameterError) as info:
        robot_control_config(lookup_from({name: value}))
    assert str(info.value).startswith(text), str(info.value)
    assert len(str(info.value)) < 200


def test_config_at_every_hard_bound_is_accepted():
    params = {name: high for name, (low, high) in LIMITS.items()}
    params.update(linear_speed_mps=3.0, angular_speed_radps=4.0)
    config = robot_control_config(lookup_from(params))
    assert (config.timeout_s, config.rate_hz, config.stop_repeats) == (2.0, 100.0, 20)
    RobotControl(lambda v: None, **{k: getattr(config, k) for k in config._fields
                                    if k not in ('cmd_vel_topics', 'queue_size')})


@pytest.mark.parametrize('topics, text', [
    (['bad topic!'], "parameter cmd_vel_topics must name a topic: 'bad topic!' is not a legal ROS topic name"),
    (['cmd_vel', '2fast'], "'2fast' is not a legal"), (['a//b'], "'a//b' is not a legal"),
    (['cmd_vel/'], "'cmd_vel/' is not a legal"), (['cmd_vel', 'cmd_vel'], 'names cmd_vel twice'),
    ([5], 'must name a topic: a topic name must be a string, got 5'), (5, 'must be a list of topic names, got 5'),
    ([], 'must name at least one topic')])
def test_config_refuses_topic_names_ros_would_refuse(topics, text):
    with pytest.raises(ParameterError, match='parameter cmd_vel_topics') as info:
        robot_control_config(lookup_from({'cmd_vel_topics': topics}))
    assert text in str(info.value)


def test_config_refuses_two_spellings_of_one_topic():
    resolve = {'cmd_vel': '/cmd_vel', '/cmd_vel': '/cmd_vel'}.get
    with pytest.raises(ParameterError, match='names /cmd_vel twice'):
        robot_control_config(lookup_from({'cmd_vel_topics': ['cmd_vel', '/cmd_vel']}), resolve)


@pytest.mark.parametrize('topics', [['cmd_vel'], ['/summit_xl_control/cmd_vel', '~cmd_vel', 'ns/cmd_vel_2']])
def test_config_accepts_legal_topic_names(topics):
    assert robot_control_config(lookup_from({'cmd_vel_topics': topics})).cmd_vel_topics == tuple(topics)


@pytest.mark.parametrize('timeout', [math.inf, -math.inf, math.nan, 0, -1, 'soon', None])
def test_watchdog_refuses_a_timeout_that_never_expires_or_is_not_a_number(timeout):
    with pytest.raises(ValueError, match='timeout_s must be a finite number > 0'):
        Watchdog(timeout)


def test_error_messages_do_not_format_huge_values():
    with pytest.raises(ParameterError) as info:
        robot_control_config(lookup_from({'cmd_vel_topics': ['x y'] * 10 ** 5}))
    assert len(str(info.value)) < 300
    with pytest.raises(ParameterError) as info:
        robot_control_config(lookup_from({'timeout_s': 'x' * 10 ** 6}))
    assert len(str(info.value)) < 300
