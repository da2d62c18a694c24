"""The velocity multiplexer's arbitration and its config file (sk_tracking.control.mux*), no ROS."""

import inspect
import math
import os
import subprocess

import pytest

from sk_tracking.control.mux import ZERO, CmdVelMux
from sk_tracking.control.mux_config import MUX_PARAMETERS, MuxConfigError, MuxInput, MuxLock, load_mux_config, mux_config
from sk_tracking.core.params import MISSING, ParameterError

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHIPPED = os.path.join(ROOT, 'config', 'cmd_vel_mux.yaml')

LOW = MuxInput('low', 'low/cmd_vel', 10, 0.5)
HIGH = MuxInput('high', 'high/cmd_vel', 20, 0.5)
STOP = MuxLock('stop', 'stop', 15, None, 'bool')
HEARTBEAT = MuxLock('heartbeat', 'heartbeat', 255, 1.0, 'bool')


def twist(x, z=0.0):
    return (x, 0.0, 0.0, 0.0, 0.0, z)


class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


class Rig:
    """A mux on a fake clock, recording (time, Twist) for every publish."""

    def __init__(self, inputs=(LOW, HIGH), locks=(STOP,), **kwargs):
        self.clock = Clock()
        self.sent = []
        self.warnings = []
        self.selections = []
        self.mux = CmdVelMux(lambda v: self.sent.append((self.clock.now, v)), inputs, locks, clock=self.clock,
                             warn=self.warnings.append, on_select=self.selections.append, **kwargs)

    def run(self, seconds, step_s=0.01, **inputs):
        """Advances the clock by ``seconds``, feeding each named input every ``step_s`` and ticking."""
        end = self.clock.now + seconds
        while self.clock.now < end - 1e-9:
            self.clock.now += step_s
            for name, value in inputs.items():
                self.mux.on_input(name, value)
            self.mux.tick()

    def values(self):
        return [v for _, v in self.sent]


def test_the_higher_priority_input_overrides_the_lower_one():
    rig = Rig()
    rig.run(0.2, low=twist(0.1))
    assert rig.values()[-1] == twist(0.1) and rig.mux.selected == 'low'
    rig.sent.clear()
    rig.run(0.2, high=twist(-0.3), low=twist(0.1))
    assert rig.values() and all(v == twist(-0.3) for v in rig.values())
    assert rig.mux.selected == 'high' and rig.selections == ['low', 'high']


def test_a_lower_priority_newcomer_does_not_take_over():
    rig = Rig()
    rig.run(0.2, high=twist(0.3))
    rig.sent.clear()
    rig.run(0.5, high=twist(0.3), low=twist(0.1))
    assert rig.values() and set(rig.values()) == {twist(0.3)} and rig.mux.selected == 'high'


def test_a_dead_input_is_ignored_after_its_timeout_and_the_lower_one_drives_again():
    rig = Rig()
    rig.run(0.2, low=twist(0.1), high=twist(0.5))
    rig.sent.clear()
    died_s = rig.clock.now
    rig.run(1.0, low=twist(0.1))
    first_low = next(t for t, v in rig.sent if v == twist(0.1))
    assert 0.5 <= first_low - died_s <= 0.52, 'the low input takes over right after the timeout'
    assert all(v == twist(0.5) for t, v in rig.sent if t < first_low)
    assert rig.mux.selected == 'low'


def test_a_held_lock_forces_zero_at_once_and_for_as_long_as_it_is_held():
    rig = Rig()
    rig.run(0.2, low=twist(0.2))
    rig.sent.clear()
    rig.mux.on_lock('stop', True)
    assert rig.values() == [ZERO], 'the first zero goes out when the lock is taken'
    rig.run(1.0, low=twist(0.2))
    # Held: nothing but zeros, stop_repeats of them (the safety layer's stop), then silence.
    assert rig.values() == [ZERO] * 3, 'held: zeros only'
    assert rig.mux.selected == ''
    assert rig.mux.status().level == 1 and 'held by lock stop' in rig.mux.status().message
    rig.mux.on_lock('stop', False)
    rig.run(0.1, low=twist(0.2))
    assert rig.values()[-1] == twist(0.2) and rig.mux.selected == 'low'


def test_an_input_above_the_lock_still_drives():
    rig = Rig()
    rig.mux.on_lock('stop', True)
    rig.run(0.3, low=twist(0.2), high=twist(0.4))
    assert rig.values()[-1] == twist(0.4) and rig.mux.selected == 'high'


def test_a_lock_with_a_timeout_is_held_when_never_heard_or_silent():
    rig = Rig(locks=(HEARTBEAT,))
    rig.run(0.3, high=twist(0.4))
    assert twist(0.4) not in rig.values() and set(rig.values()) <= {ZERO}, 'a heartbeat lock never heard holds the base'
    rig.sent.clear()
    for _ in range(50):
        rig.mux.on_lock('heartbeat', False)
        rig.run(0.01, high=twist(0.4))
    assert rig.values()[-1] == twist(0.4)
    rig.sent.clear()
    rig.run(1.5, high=twist(0.4))  # the heartbeat falls silent for longer than its 1 s
    assert rig.values()[-1] == ZERO and twist(0.4) in rig.values()


def test_every_input_silent_gives_zero_stop_repeats_times_then_silence():
    rig = Rig(stop_repeats=3, rate_hz=20.0)
    rig.run(0.3, low=twist(0.1), high=twist(0.2))
    last_s = rig.clock.now
    rig.run(0.1)  # a value held back by the rate limit goes out within a period
    assert rig.values()[-1] == twist(0.2)
    rig.sent.clear()
    rig.run(2.9)
    # While the inputs are still fresh the last command repeats once per period; when
    # they go stale, stop_repeats zeros, then silence.
    zeros = [(t, v) for t, v in rig.sent if v == ZERO]
    assert rig.values()[-3:] == [ZERO] * 3 and len(zeros) == 3 and set(rig.values()) <= {ZERO, twist(0.2)}
    times = [t for t, _ in zeros]
    assert 0.5 <= times[0] - last_s <= 0.52, 'the first zero when the timeout expires'
    assert all(b - a >= 0.05 * 0.99 for a, b in zip(times, times[1:])), 'one period apart'
    assert rig.mux.selected == '' and rig.mux.status().message.startswith('idle')


def test_nothing_is_published_before_any_input():
    rig = Rig()
    rig.run(2.0)
    assert rig.sent == []


def test_equal_priorities_the_newcomer_wins_until_it_stops():
    first, second = MuxInput('a', 'a', 50, 0.5), MuxInput('b', 'b', 50, 0.5)
    rig = Rig(inputs=(first, second), locks=())
    rig.run(0.2, a=twist(0.1))
    rig.run(0.2, a=twist(0.1), b=twist(0.3))
    assert rig.values()[-8:] == [twist(0.3)] * 8, 'no interleaving of two equal sources'
    rig.run(1.0, a=twist(0.1))
    assert rig.values()[-1] == twist(0.1)


@pytest.mark.parametrize('bad', [float('nan'), float('inf'), -float('inf')])
def test_non_finite_twists_are_dropped_with_a_warning_and_are_no_sign_of_life(bad):
    rig = Rig()
    rig.run(0.1, low=twist(0.1))
    rig.run(0.03)
    rig.sent.clear()
    assert rig.mux.on_input('low', twist(bad)) is False
    assert rig.sent == [] and rig.mux.dropped == 1 and 'not finite' in rig.warnings[0]
    rig.run(1.0, low=twist(0.0, bad))
    assert not any(math.isnan(x) or math.isinf(x) for v in rig.values() for x in v)
    assert rig.values()[-3:] == [ZERO] * 3 and rig.values().count(ZERO) == 3, \
        'only non-finite messages: the input went stale and stopped'
    assert set(rig.values()) <= {ZERO, twist(0.1)}


def test_the_output_rate_is_capped_and_the_newest_message_goes_out():
    rig = Rig(rate_hz=20.0)
    rig.run(1.0, step_s=0.001, low=twist(0.1))
    assert 19 <= len(rig.sent) <= 21, len(rig.sent)
    rig.run(0.1, step_s=0.001, low=twist(0.2))
    assert rig.values()[-1] == twist(0.2)


def test_shutdown_publishes_one_zero_and_then_nothing():
    rig = Rig()
    rig.run(0.1, low=twist(0.1))
    rig.sent.clear()
    rig.mux.shutdown()
    rig.run(1.0, low=twist(0.1))
    assert rig.values() == [ZERO]


@pytest.mark.parametrize('kwargs, match', [
    (dict(inputs=(MuxInput('x', 'x', 1, float('inf')),)), 'timeout_s'),
    (dict(inputs=(MuxInput('x', 'x', 256, 0.5),)), 'priority'),
    (dict(inputs=(LOW, LOW)), 'unique'),
    (dict(stop_repeats=0), 'stop_repeats'),
    (dict(rate_hz=float('inf')), 'rate_hz')])
def test_the_constructor_refuses_bad_settings(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Rig(**kwargs)


# --- the config file -----------------------------------------------------------------------

def write(tmp_path, text):
    path = tmp_path / 'mux.yaml'
    path.write_text(text)
    return str(path)


GOOD = ('inputs:\n'
        '  - {name: a, topic: a/cmd_vel, priority: 10, timeout_s: 0.5}\n'
        '  - name: b\n'
        '    topic: b/cmd_vel\n'
        '    priority: 20\n'
        '    timeout_s: 0.5\n'
        'locks:\n'
        '  - {name: e_stop, topic: e_stop, kind: bool, priority: 255, timeout_s: 2.0}\n')


def test_the_shipped_config_loads_and_the_alarm_lock_sits_between_gestures_and_sway():
    inputs, locks = load_mux_config(SHIPPED)
    by_name = {i.name: i for i in inputs}
    assert locks[0].kind == 'alarm' and locks[0].timeout_s is None
    assert by_name['gestures'].priority <= locks[0].priority < by_name['fall_sway'].priority


def test_a_good_file_gives_inputs_and_locks(tmp_path):
    inputs, locks = load_mux_config(write(tmp_path, GOOD))
    assert inputs == (MuxInput('a', 'a/cmd_vel', 10, 0.5), MuxInput('b', 'b/cmd_vel', 20, 0.5))
    assert locks == (MuxLock('e_stop', 'e_stop', 255, 2.0, 'bool'),)


@pytest.mark.parametrize('old, new, expected', [
    ('timeout_s: 0.5}', 'timeout_s: .inf}', 'line 2: inputs[0].timeout_s must be a finite number of seconds'),
    ('    timeout_s: 0.5\n', '    timeout_s: 30\n', 'line 6: inputs[1].timeout_s must be'),
    ('    timeout_s: 0.5\n', '    timeout_s: -1\n', 'line 6: inputs[1].timeout_s must be'),
    ('    priority: 20\n', '    priority: 300\n', 'line 5: inputs[1].priority must be a whole number in [0, 255]'),
    ('    priority: 20\n', '    priority: true\n', 'line 5: inputs[1].priority must be'),
    ('    priority: 20\n', '    priority: 20\n    prio: 3\n', "line 6: inputs[1]: unknown key 'prio'"),
    ('  - name: b\n', '  - name: a\n', 'line 3: inputs[1].name a is given twice (first at inputs[0])'),
    ('    topic: b/cmd_vel\n', '    topic: a/cmd_vel\n', 'line 4: inputs[1].topic a/cmd_vel is given twice'),
    ('topic: e_stop', 'topic: a/cmd_vel', 'line 8: locks[0].topic a/cmd_vel is given twice'),
    ('topic: b/cmd_vel', 'topic: "bad topic!"', 'line 4: inputs[1].topic'),
    ('kind: bool', 'kind: button', 'line 8: locks[0].kind must be one of bool, alarm'),
    ('timeout_s: 2.0}', 'timeout_s: .nan}', 'line 8: locks[0].timeout_s must be'),
    ('    timeout_s: 0.5\n', '', 'line 3: inputs[1]: timeout_s is missing'),
    ('locks:', 'lockz:', "line 7: unknown key 'lockz'"),
    ('    priority: 20\n', '    priority: 20\n    priority: 30\n', "line 6: key 'priority' appears twice"),
])
def test_a_bad_file_is_refused_naming_file_line_and_key(tmp_path, old, new, expected):
    assert old in GOOD
    path = write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(MuxConfigError) as err:
        load_mux_config(path)
    assert str(err.value).startswith('parameter config: %s: ' % path)
    assert expected in str(err.value), str(err.value)


@pytest.mark.parametrize('text, expected', [
    ('', 'must be a mapping with inputs'), ('inputs: []\n', 'inputs must be a non-empty list'),
    ('locks: []\n', 'inputs must be a non-empty list'), ('inputs: [3]\n', 'inputs[0] must be a mapping')])
def test_a_file_without_inputs_is_refused(tmp_path, text, expected):
    with pytest.raises(MuxConfigError, match=expected.replace('[', r'\[')):
        load_mux_config(write(tmp_path, text))


def test_a_missing_file_is_refused_naming_it():
    with pytest.raises(MuxConfigError, match='parameter config: /nonexistent/mux.yaml: cannot read'):
        load_mux_config('/nonexistent/mux.yaml')


def lookup(values):
    return lambda name: values.get(name, MISSING)


def test_the_mux_constructors_defaults_are_the_declared_ones():
    signature = inspect.signature(CmdVelMux).parameters
    for name in ('stop_repeats', 'rate_hz'):
        assert signature[name].default == MUX_PARAMETERS.default(name)


def test_parameters_default_and_are_checked(tmp_path):
    config = mux_config(lookup({}), SHIPPED)
    assert (config.output_topic, config.stop_repeats, config.rate_hz, config.config) == ('cmd_vel', 3, 50.0, SHIPPED)
    for name, value in [('stop_repeats', 0), ('stop_repeats', 21), ('rate_hz', float('inf')), ('rate_hz', 1000),
                        ('output_topic', 'bad topic'), ('output_topic', 'fall/cmd_vel')]:
        with pytest.raises(ParameterError, match='parameter %s' % name):
            mux_config(lookup({name: value}), SHIPPED)


# --- the launch file ------------------------------------------------------------------------

def node_args(launch, node):
    """The command line roslaunch would start ``node`` with (no master needed)."""
    out = subprocess.run(['roslaunch', '--args', node, os.path.join(ROOT, 'launch', launch)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return out.stdout.split()


def remapped(args, name):
    return next((a.split(':=', 1)[1] for a in args if a.startswith(name + ':=')), name)


@pytest.mark.system
def test_two_demos_one_base_routes_both_demos_and_the_alarm_into_the_mux_only():
    inputs, locks = load_mux_config(SHIPPED)
    topics = {spec.name: spec.topic for spec in inputs + locks}
    control = node_args('two_demos_one_base.launch', '/robot_control')
    assert remapped(control, 'cmd_vel') == topics['gestures']
    assert remapped(control, '/summit_xl_control/cmd_vel') not in ('/summit_xl_control/cmd_vel', 'cmd_vel')
    fall = node_args('two_demos_one_base.launch', '/fall_detector')
    assert remapped(fall, 'fall/cmd_vel') == topics['fall_sway']
    assert remapped(fall, 'alarm') == topics['fall_alarm']
    sim = node_args('two_demos_one_base.launch', '/simulator')
    assert remapped(sim, 'cmd_vel') == mux_config(lookup({}), SHIPPED).output_topic
