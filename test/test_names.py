"""The one check of topic names, frame ids and node names (sk_tracking.core.names), against
rosgraph.names, and every config builder's topic and frame parameters going through it (#26).
"""

import os
import random
import re

import pytest
import rosgraph.names

from sk_tracking.control.mux_config import mux_config
from sk_tracking.control.robot_control_config import robot_control_config
from sk_tracking.core import names
from sk_tracking.core.params import MISSING, ParameterError, Params
from sk_tracking.learning.detector_config import detector_config
from sk_tracking.perception.publisher_config import publisher_config
from sk_tracking.perception.skeleton_config import skeleton_config
from sk_tracking.perception.video_time import video_time_config
from sk_tracking.sim.config import simulator_config
from sk_tracking.viz.frames import static_frame_config

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MUX_YAML = os.path.join(ROOT, 'config', 'cmd_vel_mux.yaml')

GOOD_TOPICS = ['H_Topic', '/H_Topic', 'cmd_vel', '/summit_xl_control/cmd_vel', '~acted', '~a/b', 'a1/b_2/c',
               'humans/bodies/tracked', 'a/1b', 'x', '/0Z', '/_a']
BAD_TOPICS = ['', 'bad topic!', 'a b', '1abc', '_a', '/', '/a b', '//a', 'a//b', 'a/', '/a/', '~', '~/a', '/~a', 'a~b',
              'a-b', 'a.b', 'topic:x', 'é', 'a\n', ' a', 'a\x00', '/clock', '/rosout', '/tf', '/tf_static',
              '/diagnostics']
GOOD_FRAMES = ['camera', 'base_link', 'odom', 'drone/odom', 'camera_color_optical_frame', 'body_b1', 'a1']
BAD_FRAMES = ['', '/camera', 'a b', '~camera', '1cam', 'cam/', 'a//b', 'cam-era', 'cam.link', ' camera ', 'ü']
GOOD_NODES = ['robot_control', 'mediapipe', 'a', 'robot_control2', 'r_1']
BAD_NODES = ['', 'bad name', 'a/b', '/a', '~a', '1a', '_a', 'a-b', 'a.b', 'é']

ALPHABET = 'aZ09_/~ !-.:é'


def random_names(n, seed=26):
    rng = random.Random(seed)
    return [''.join(rng.choice(ALPHABET) for _ in range(rng.randint(0, 6))) for _ in range(n)]


@pytest.mark.parametrize('name', GOOD_TOPICS)
def test_legal_topic_names_are_accepted(name):
    assert names.topic_name_problem(name) is None
    assert rosgraph.names.is_legal_name(name)


@pytest.mark.parametrize('name', BAD_TOPICS)
def test_bad_topic_names_are_refused_naming_them(name):
    problem = names.topic_name_problem(name)
    assert problem and repr(name)[:20] in problem


@pytest.mark.parametrize('value', [5, None, ['a'], {'a': 1}, True, 1.5])
def test_a_topic_name_must_be_a_string(value):
    assert 'must be a string' in names.topic_name_problem(value)


def test_the_topic_rule_is_rosgraphs_legal_name_without_its_loopholes():
    # Everything accepted is legal to rosgraph; everything legal to rosgraph in ASCII is
    # accepted but the spellings that resolve elsewhere and ROS's own topics.
    for name in random_names(20000) + GOOD_TOPICS + BAD_TOPICS:
        ours = names.topic_name_problem(name) is None
        theirs = rosgraph.names.is_legal_name(name)
        if ours:
            assert theirs, name
        elif theirs and name.isascii():
            loophole = (name in ('', '/', '~') or name.endswith('/') or name.startswith('~/')
                        or name in names.SYSTEM_TOPICS)
            assert loophole, 'refused %r, which rosgraph takes and resolves as itself' % name


def test_the_node_rule_is_rosgraphs_legal_base_name():
    for name in random_names(20000) + GOOD_NODES + BAD_NODES:
        ours = names.node_name_problem(name) is None
        if name.isascii():
            assert ours == rosgraph.names.is_legal_base_name(name), name
        else:
            assert not ours, name


@pytest.mark.parametrize('name', GOOD_FRAMES)
def test_legal_frame_ids_are_accepted(name):
    assert names.frame_id_problem(name) is None


@pytest.mark.parametrize('name', BAD_FRAMES)
def test_bad_frame_ids_are_refused(name):
    assert names.frame_id_problem(name)


def test_a_frame_id_is_a_relative_legal_name():
    for name in random_names(20000):
        if names.frame_id_problem(name) is None:
            assert rosgraph.names.is_legal_name(name) and not name.startswith(('/', '~')), name


def test_params_reads_name_the_parameter():
    p = Params({'t': 'bad topic!', 'f': '/camera', 'ts': 'a, b c', 'e': ''}.get)
    with pytest.raises(ParameterError, match=r"parameter t must name a topic: 'bad topic!'"):
        p.topic('t', 'x')
    with pytest.raises(ParameterError, match=r"parameter f must name a TF frame: '/camera'"):
        p.frame_id('f', 'x')
    with pytest.raises(ParameterError, match=r"parameter ts must name a topic: 'b c'"):
        p.topics('ts', '')
    with pytest.raises(ParameterError, match='parameter e must name a topic'):
        p.topic('e', 'x')
    assert p.topic('e', 'x', optional=True) == ''
    assert Params(lambda name: MISSING).topics('none', '', optional=True) == ()
    assert Params({'ts': ' a ,/b '}.get).topics('ts', '') == ('a', '/b')


@pytest.mark.parametrize('args, what', [
    (['__name:=bad name'], '__name:=bad name'),
    (['_x:=1', '__name:=a/b'], '__name:=a/b'),
    (['__ns:=a b'], '__ns:=a b'),
    (['H_Topic:=bad topic!'], 'H_Topic:=bad topic!'),
    (['bad key:=H_Topic'], 'bad key:=H_Topic'),
    (['cmd_vel:=/clock'], 'cmd_vel:=/clock'),
])
def test_bad_names_on_the_command_line_are_named(args, what):
    assert names.command_line_problem(args).startswith(what + ': ')


def test_good_command_lines_pass():
    assert names.command_line_problem(['__name:=robot_control', '__ns:=/demo/', '_topic:=bad topic!',
                                       'H_Topic:=/H_Topic', '__log:=/tmp/x y.log', '__master:=http://h:1',
                                       'plain', '~image:=camera/image_raw'], '/sim') == ''
    # Off ROS's own topics is fine (video_time_slow_simulator.test's simulator reads a late /clock).
    assert names.command_line_problem(['/clock:=/simulator_clock', '__name:=simulator']) == ''
    assert names.command_line_problem([], 'a b').startswith('ROS_NAMESPACE=a b: ')


# -- every builder: each parameter that names a topic or a frame goes through the check --

NAME_PARAMETER = re.compile(r'(^|_)(topics?|frame|frame_id)$')


def _robot_control(lookup):
    return robot_control_config(lookup, lambda t: t if t.startswith('/') else '/' + t)


#: builder -> parameters it needs to get as far as its names (a detector needs a model).
BUILDERS = {
    'publisher_config': (publisher_config, {}),
    'skeleton_config': (skeleton_config, {}),
    'video_time_config': (video_time_config, {'video_time': True}),
    'detector_config': (detector_config, {'model': 'm'}),
    'simulator_config': (simulator_config, {'follow_clock': True}),
    'static_frame_config': (static_frame_config, {}),
    'robot_control_config': (_robot_control, {}),
    'mux_config': (lambda lookup: mux_config(lookup, MUX_YAML), {}),
}


def name_parameters(build, base):
    asked = []

    def lookup(name):
        asked.append(name)
        return base.get(name, MISSING)
    build(lookup)
    return sorted({n for n in asked if NAME_PARAMETER.search(n)})


def bad_values(parameter):
    if parameter.endswith('topics'):
        return [['bad topic!'], 'a, bad topic!', ['/clock']]
    if 'frame' in parameter:
        return ['/camera', 'a b', 5]
    return ['bad topic!', '/clock', 5, ['a']]


def builder_cases():
    return list(_builder_cases())


def _builder_cases():
    for label, (build, base) in sorted(BUILDERS.items()):
        for parameter in name_parameters(build, base):
            for value in bad_values(parameter):
                yield pytest.param(build, base, parameter, value, id='%s-%s-%r' % (label, parameter, value))


def test_every_builder_reads_some_name():
    found = {label: name_parameters(build, base) for label, (build, base) in BUILDERS.items()}
    assert all(found.values()), found
    assert 'frame_id' in found['publisher_config'] and 'odom_frame' in found['simulator_config']


@pytest.mark.parametrize('build, base, parameter, value', builder_cases())
def test_a_bad_name_in_any_builder_is_refused_naming_the_parameter(build, base, parameter, value):
    values = dict(base, **{parameter: value})
    with pytest.raises(ParameterError, match=r'parameters? %s\b' % parameter):
        build(lambda name: values.get(name, MISSING))


# -- the command line, before rospy.init_node --

@pytest.mark.parametrize('arg, words', [
    ('__name:=bad name', "bad name: __name:=bad name: 'bad name' is not a legal ROS node name"),
    ('_threshold:=null', "bad parameter: parameter threshold: 'null' reads as YAML with an empty (null) value"),
    ('_stop_repeats:=2147483648', 'bad parameter: parameter stop_repeats: the integer 2147483648'),
    ('_x:="a\\0b"', 'bad parameter: parameter x:'),
    ('_x:=a: b: c', 'bad parameter: invalid command-line parameters: mapping values are not allowed here'),
])
def test_init_node_refuses_what_rospy_would_choke_on_in_one_line(arg, words, capsys):
    from sk_tracking.ros.params import init_node
    with pytest.raises(SystemExit) as end:
        init_node('robot_control', argv=['robot_control.py', arg])
    assert end.value.code == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and err.startswith('robot_control: ' + words), err


@pytest.mark.parametrize('value', [None, 2 ** 31, -2 ** 31 - 1, 'a\x00b', [1, None], {'a': {'b': None}}, {1: 2}])
def test_values_xmlrpc_cannot_carry_are_named(value):
    from sk_tracking.core.params import parameter_value_problem
    assert parameter_value_problem(value)


@pytest.mark.parametrize('value', [0, 2 ** 31 - 1, -2 ** 31, 1e308, float('inf'), '', 'a\tb\n', [], {}, True, [1, 'x']])
def test_values_xmlrpc_carries_pass(value):
    from sk_tracking.core.params import parameter_value_problem
    assert parameter_value_problem(value) == ''
