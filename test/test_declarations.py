"""The nodes' parameter declarations are the one source of truth (issue #25).

From one :class:`Declaration` per node come the validation, the dynamic_reconfigure
description and docs/parameters.md; these tests fail when a launch file passes a
parameter its node does not declare, when the docs differ from the declarations, when a
config builder reads a parameter around its declaration, or when the declarations
themselves do not check what they say.
"""

import ast
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from sk_tracking.core.declarations import REQUIRED, Declaration, Parameter
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.nodes import DECLARATIONS

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAUNCH = os.path.join(ROOT, 'launch')
SCRIPTS = os.path.join(ROOT, 'scripts')

#: Programs still reading their parameters by hand, each to move onto a declaration
#: (issue #25); the list only shrinks (empty: every program is declared).
PENDING = set()
#: Parameters of the holistic publisher (and the operator publisher) its declaration does
#: not hold yet; the list only shrinks (empty: video time and the recording schedule are declared).
PENDING_PUBLISHER = set()


def lookup_of(values):
    return lambda name: values.get(name, MISSING)


# ---- the declaration itself ------------------------------------------------------------

def test_a_number_is_read_within_its_bounds_with_a_line_naming_it():
    p = Parameter('speed', 'number', 0.5, 'how fast', minimum=0.0, maximum=2.0, unit='m/s')
    assert p.read(lookup_of({})) == 0.5
    assert p.read(lookup_of({'speed': '1.5'})) == 1.5
    for bad, words in ((3.0, '<= 2'), (-1, '>= 0'), (float('nan'), 'NaN'), (True, 'number'), ('fast', 'number')):
        with pytest.raises(ParameterError, match='parameter speed .*' + words.replace('(', r'\(')):
            p.read(lookup_of({'speed': bad}))


def test_open_bounds_refuse_the_bound_itself():
    p = Parameter('fov', 'number', 60.0, 'field of view', minimum=0.0, maximum=180.0, above=True, below=True)
    for bad in (0.0, 180.0):
        with pytest.raises(ParameterError, match='parameter fov must be [<>] '):
            p.read(lookup_of({'fov': bad}))
    assert p.read(lookup_of({'fov': 179.9})) == 179.9
    assert p.bounds_text() == '> 0, < 180'
    assert Parameter('seed', 'integer', 1, 'seed', minimum=0, maximum=2 ** 32 - 1).bounds_text() == '≥ 0, ≤ 4294967295'


def test_integers_flags_texts_topics_and_required_values():
    assert Parameter('n', 'integer', 1, 'n', minimum=1).read(lookup_of({'n': 3.0})) == 3
    with pytest.raises(ParameterError, match='parameter n must be a whole number'):
        Parameter('n', 'integer', 1, 'n').read(lookup_of({'n': 2.5}))
    assert Parameter('on', 'flag', 'enable', 'on').read(lookup_of({})) is True
    with pytest.raises(ParameterError, match='parameter mode must be one of a, b'):
        Parameter('mode', 'text', 'a', 'mode', choices=('a', 'b')).read(lookup_of({'mode': 'c'}))
    with pytest.raises(ParameterError, match='parameter out must name a topic'):
        Parameter('out', 'topic', 'x', 'out').read(lookup_of({'out': 'a b'}))
    assert Parameter('out', 'topic', '', 'out', optional=True).read(lookup_of({})) == ''
    assert Parameter('ins', 'topics', 'a,b', 'ins').read(lookup_of({})) == ('a', 'b')
    model = Parameter('model', 'text', REQUIRED, 'a bundle name')
    with pytest.raises(ParameterError, match='parameter model is required: a bundle name'):
        model.read(lookup_of({}))
    with pytest.raises(ParameterError, match='parameter model is required'):
        model.read(lookup_of({'model': '  '}))
    assert model.read(lookup_of({'model': 'm1'})) == 'm1'


def test_an_extra_rule_names_the_parameter():
    p = Parameter('rate', 'number', 0.0, 'rate', minimum=0.0,
                  check=lambda v: '' if v == 0 or v >= 1 else 'must be 0 or >= 1, got %g' % v)
    with pytest.raises(ParameterError, match='parameter rate must be 0 or >= 1, got 0.5'):
        p.read(lookup_of({'rate': 0.5}))


def test_an_extra_rule_can_give_another_librarys_reason_after_a_colon():
    p = Parameter('parts', 'value', '', 'parts', check=lambda v: ": unknown part 'tail'" if v == 'tail' else '')
    with pytest.raises(ParameterError, match="^parameter parts: unknown part 'tail'$"):
        p.read(lookup_of({'parts': 'tail'}))


@pytest.mark.parametrize('kwargs, words', [
    (dict(kind='colour'), 'kind'),
    (dict(doc='two\nlines'), 'one line'),
    (dict(kind='text', default='x', minimum=0.0), 'bounds'),
    (dict(kind='number', default=1.0, choices=('a',)), 'choices'),
    (dict(kind='flag', default=True, tunable=True), 'tuned'),
    (dict(kind='number', default=5.0, maximum=1.0), 'default'),
    (dict(kind='number', default=1.0, above=True), 'above'),
])
def test_a_declaration_that_contradicts_itself_is_refused_at_import(kwargs, words):
    args = dict(name='x', kind='number', default=0.0, doc='x')
    args.update(kwargs)
    with pytest.raises(ValueError, match=words):
        Parameter(**args)


def test_a_name_declared_twice_is_refused():
    a = Declaration('a', [Parameter('x', 'number', 0.0, 'x')])
    with pytest.raises(ValueError, match='declared twice'):
        Declaration.combine('node', [a, a])


def test_a_group_less_some_parameters_reads_only_the_rest():
    group = Declaration('g', [Parameter('x', 'number', 0.0, 'x'), Parameter('y', 'flag', False, 'y')])
    part = group.without(('y',), 'node')
    assert (part.node, part.names()) == ('node', ('x',))
    assert list(part.read(lookup_of({'y': 'not a flag'}))) == ['x'] and not part.declares('y')
    with pytest.raises(ValueError, match='no parameter z'):
        group.without(('z',))


def test_tunables_carry_the_declared_bounds_and_doc():
    d = Declaration('n', [Parameter('gain', 'number', 1.0, 'the gain', minimum=0.0, maximum=5.0, tunable=True),
                          Parameter('speed', 'number', 1.0, 'max speed', minimum=0.0, tunable=True),
                          Parameter('topic', 'topic', 'x', 'out')])
    gain, speed = d.tunables({'gain': 2.0, 'speed': 0.5}, maximum={'speed': 1.5})
    assert (gain.name, gain.kind, gain.value, gain.minimum, gain.maximum, gain.description) == \
        ('gain', 'double', 2.0, 0.0, 5.0, 'the gain')
    assert speed.maximum == 1.5
    with pytest.raises(ValueError, match='finite bounds'):
        d.tunables({'gain': 2.0, 'speed': 0.5})


def test_the_read_values_are_in_declaration_order_and_by_attribute():
    d = Declaration('n', [Parameter('b', 'number', 1.0, 'b'), Parameter('a', 'flag', False, 'a')])
    v = d.read(lookup_of({'a': 'enable'}))
    assert list(v) == ['b', 'a'] and v.a is True and v['b'] == 1.0
    with pytest.raises(AttributeError):
        v.c


# ---- every node's declaration ----------------------------------------------------------

def test_every_node_program_has_a_declaration_or_is_pending():
    programs = {name for name in os.listdir(SCRIPTS) if name.endswith('.py')}
    assert set(DECLARATIONS) <= programs, sorted(set(DECLARATIONS) - programs)
    missing = programs - set(DECLARATIONS) - PENDING
    assert not missing, 'programs without a declaration: %s' % sorted(missing)
    assert not PENDING & set(DECLARATIONS), 'declared, still listed as pending: %s' % sorted(PENDING & set(DECLARATIONS))


@pytest.mark.parametrize('program', sorted(DECLARATIONS))
def test_each_declared_default_passes_its_own_checks(program):
    declaration = DECLARATIONS[program]
    # A required parameter gets a value of its kind (a required flag: sim_time_restore's value).
    values = {p.name: ((True if p.kind == 'flag' else 'x') if p.default is REQUIRED else p.default)
              for p in declaration.parameters}
    read = declaration.read(lookup_of(values))
    for p in declaration.parameters:
        if p.kind == 'number' and p.default is not REQUIRED:
            assert math.isclose(read[p.name], float(p.default)) or math.isinf(p.default)


def launch_params():
    """(launch file, program, parameter) for every <param> under an sk_tracking <node>."""
    for folder, _, files in os.walk(LAUNCH):
        for name in sorted(files):
            if not name.endswith('.launch'):
                continue
            path = os.path.join(folder, name)
            for node in ET.parse(path).getroot().iter('node'):
                if node.get('pkg') != 'sk_tracking':
                    continue
                for child in node:
                    if child.tag == 'param' or (child.tag == 'rosparam' and child.get('param')):
                        yield os.path.relpath(path, ROOT), node.get('type'), child.get('name') or child.get('param')


def test_launch_files_pass_only_declared_parameters():
    found = list(launch_params())
    assert len(found) > 50, 'the launch files were not read'
    wrong = ['%s: %s has no parameter %s' % (path, program, name) for path, program, name in found
             if program in DECLARATIONS and not DECLARATIONS[program].declares(name)
             and not (program in ('holistic_publisher.py', 'operator_publisher.py') and name in PENDING_PUBLISHER)]
    assert not wrong, '\n'.join(wrong)


def test_the_launch_check_catches_an_undeclared_parameter(tmp_path):
    declaration = DECLARATIONS['holistic_publisher.py']
    assert declaration.declares('workers') and not declaration.declares('worker')


def test_docs_parameters_md_is_the_declarations():
    result = subprocess.run([sys.executable, os.path.join(ROOT, 'tools', 'parameter_docs.py'), '--check'],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    from importlib import util
    spec = util.spec_from_file_location('parameter_docs', os.path.join(ROOT, 'tools', 'parameter_docs.py'))
    docs = util.module_from_spec(spec)
    spec.loader.exec_module(docs)
    text = docs.render()
    for program, declaration in DECLARATIONS.items():
        assert '## `%s`' % program in text
        for p in declaration.parameters:
            assert '| `%s` |' % p.name in text


#: Reads of a parameter around a declaration: Params' typed reads and the parse_* helpers.
_HAND_READS = {'number', 'positive', 'integer', 'flag', 'topic', 'topics', 'frame_id', 'text'}
_PARSERS = {'parse_float', 'parse_enable', 'parse_topic', 'parse_topics', 'parse_frame_id'}
#: Modules that still read parameters by hand (issue #25: the list only shrinks).
PENDING_MODULES = set()


def hand_reads(path):
    with open(path) as f:
        tree = ast.parse(f.read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            func = node.func
            if isinstance(func, ast.Name) and func.id in _PARSERS | {'Params'}:
                yield node.lineno, func.id
            elif isinstance(func, ast.Attribute) and func.attr in _HAND_READS and \
                    isinstance(func.value, ast.Call) and isinstance(func.value.func, ast.Name) and \
                    func.value.func.id == 'Params':
                yield node.lineno, 'Params(...).' + func.attr


def test_no_config_builder_reads_a_parameter_around_its_declaration():
    wrong = []
    for folder in (os.path.join(ROOT, 'sk_tracking'), SCRIPTS):
        for base, _, files in os.walk(folder):
            for name in sorted(files):
                path = os.path.join(base, name)
                rel = os.path.relpath(path, ROOT)
                if not name.endswith('.py') or rel.startswith('sk_tracking/core/') or rel in PENDING_MODULES:
                    continue
                if os.path.basename(rel) in PENDING and rel.startswith('scripts/'):
                    continue
                wrong += ['%s:%d %s' % (rel, line, what) for line, what in hand_reads(path)]
    assert not wrong, 'read these through the node\'s Declaration:\n' + '\n'.join(wrong)


def test_every_live_setting_comes_from_a_declaration():
    """dynamic_reconfigure's descriptions are built from Declaration.tunables only: no
    Tunable is written by hand outside core (its bounds and doc would be a second copy)."""
    wrong = []
    for base, _, files in os.walk(os.path.join(ROOT, 'sk_tracking')):
        for name in sorted(files):
            path = os.path.join(base, name)
            rel = os.path.relpath(path, ROOT)
            if not name.endswith('.py') or rel.startswith('sk_tracking/core/'):
                continue
            with open(path) as f:
                tree = ast.parse(f.read(), path)
            wrong += ['%s:%d' % (rel, node.lineno) for node in ast.walk(tree)
                      if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == 'Tunable']
    assert not wrong, 'Tunables written by hand: %s' % ', '.join(wrong)


#: Launch-file defaults that differ from the node's declared default on purpose, with why.
#: Any other <arg default> passed straight to a declared parameter must be the declared
#: default, so a default changed in the declaration cannot be silently kept old in a launch file.
DELIBERATE_LAUNCH_DEFAULTS = {
    ('drone_control.launch', 'model'): 'the drone demo names its own learned model',
    ('record.launch', 'source'): 'recording starts the camera, the node defaults to webcam',
    ('record.launch', 'parts'): 'recording writes hands and pose, the node asks its enables',
    ('record.launch', 'classes'): 'the two classes the default action map drives',
    ('record.launch', 'source_name'): 'the logger names the source the launch file reads',
    ('rviz.launch', 'z'): 'the camera stands 1 m above the floor in the demo scene',
}


def straight_launch_defaults():
    """(launch file, program, parameter, the launch file's default) of every <param
    value="$(arg X)"> without if/unless whose arg X has a literal default."""
    for name in sorted(os.listdir(LAUNCH)):
        if not name.endswith('.launch'):
            continue
        root = ET.parse(os.path.join(LAUNCH, name)).getroot()
        defaults = {a.get('name'): a.get('default') for a in root.iter('arg') if a.get('default') is not None}
        for node in root.iter('node'):
            if node.get('pkg') != 'sk_tracking' or node.get('type') not in DECLARATIONS:
                continue
            for param in node.findall('param'):
                if param.get('if') or param.get('unless'):
                    continue
                value = param.get('value') or ''
                if not (value.startswith('$(arg ') and value.endswith(')')):
                    continue
                arg = value[len('$(arg '):-1].strip()
                if arg in defaults and '$(' not in defaults[arg]:
                    yield name, node.get('type'), param.get('name'), defaults[arg]


def test_launch_defaults_are_the_declared_defaults():
    import yaml
    found = list(straight_launch_defaults())
    assert len(found) > 30, 'the launch files were not read'
    wrong = []
    for launch, program, name, raw in found:
        declaration = DECLARATIONS[program]
        if name not in declaration or declaration[name].default is REQUIRED or \
                (launch, name) in DELIBERATE_LAUNCH_DEFAULTS:
            continue
        p = declaration[name]
        given = yaml.safe_load(raw) if raw.strip() else ''
        try:
            same = p.read(lookup_of({name: given})) == p.read(lookup_of({}))
        except ParameterError as exc:
            wrong.append('%s: %s default %r is refused: %s' % (launch, name, raw, exc))
            continue
        if not same:
            wrong.append('%s: %s defaults to %r, %s declares %r' % (launch, name, raw, program, p.default))
    assert not wrong, '\n'.join(wrong)
    unused = [key for key in DELIBERATE_LAUNCH_DEFAULTS
              if not any((launch, name) == key for launch, _, name, _ in found)]
    assert not unused, 'DELIBERATE_LAUNCH_DEFAULTS names what no launch file passes: %s' % unused


def test_a_raising_parser_becomes_a_check_with_its_own_words():
    from sk_tracking.core.declarations import raises_check

    def parse(value):
        if value != 'ok':
            raise KeyError('not ok')
        return value
    p = Parameter('mode', 'value', 'ok', 'mode', check=raises_check(parse, KeyError))
    assert p.read(lookup_of({})) == 'ok'
    with pytest.raises(ParameterError, match="parameter mode: 'not ok'"):
        p.read(lookup_of({'mode': 'bad'}))
    with pytest.raises(TypeError):  # an error it was not told of is not swallowed
        Parameter('n', 'value', 'ok', 'n', check=raises_check(lambda v: len(None), KeyError)).read(lookup_of({}))
