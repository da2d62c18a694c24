"""config_files.load_yaml: duplicate keys, anchors/aliases and bool/null keys are refused."""

import glob
import os
import time

import pytest

from sk_tracking.core.config_files import brief, load_yaml, loads

CONFIG = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'config')
SHIPPED = sorted(glob.glob(os.path.join(CONFIG, '*.yaml')) + glob.glob(os.path.join(CONFIG, 'robots', '*.yaml')))


class Oops(ValueError):
    pass


def write(tmp_path, text):
    path = tmp_path / 'config.yaml'
    path.write_text(text)
    return str(path)


def test_plain_files_load():
    assert loads('mapping:\n  GO: {action: GO}\n  "NO": {action: STOP}\nk: yes\n') == {
        'mapping': {'GO': {'action': 'GO'}, 'NO': {'action': 'STOP'}}, 'k': True}


@pytest.mark.parametrize('path', SHIPPED, ids=os.path.basename)
def test_every_shipped_config_passes_the_strict_reader(path):
    assert load_yaml(path, Oops) is not None


def test_duplicate_key_is_refused_naming_both_lines(tmp_path):
    path = write(tmp_path, 'mapping:\n  GO: {action: GO}\n  STOP: {action: STOP}\n  GO: {action: BACK}\n')
    with pytest.raises(Oops, match=r"config.yaml: line 4: key 'GO' appears twice in one mapping \(first on line 2\)"):
        load_yaml(path, Oops)


def test_duplicate_key_inside_a_flow_mapping_is_refused(tmp_path):
    with pytest.raises(Oops, match="key 'action' appears twice"):
        load_yaml(write(tmp_path, 'mapping:\n  GO: {action: GO, action: BACK}\n'), Oops)


def test_same_key_in_different_mappings_is_fine():
    assert loads('a: {x: 1}\nb: {x: 2}\n') == {'a': {'x': 1}, 'b': {'x': 2}}


@pytest.mark.parametrize('key', ['ON', 'OFF', 'NO', 'yes', 'True', 'off', '~', 'null'])
def test_plain_keys_yaml_reads_as_booleans_or_null_are_refused(tmp_path, key):
    with pytest.raises(Oops, match='line 2: key %s reads as (a boolean|null) in YAML; quote it' % key):
        load_yaml(write(tmp_path, 'mapping:\n  %s: {action: STOP}\n' % key), Oops)


@pytest.mark.parametrize('key', ['"ON"', "'NO'"])
def test_quoted_keys_stay_names(key):
    assert list(loads('%s: 1\n' % key)) == [key.strip('\'"')]


@pytest.mark.parametrize('text, what', [('a: &x 1\nb: *x\n', 'anchor &x'),
                                        ('a: [1]\nb: *x\n', 'alias \\*x'),
                                        ('base: {a: 1}\nc:\n  <<: {a: 2}\n', 'merge key')])
def test_anchors_aliases_and_merges_are_refused(tmp_path, text, what):
    with pytest.raises(Oops, match=what):
        load_yaml(write(tmp_path, text), Oops)


def test_billion_laughs_is_refused_at_once(tmp_path):
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    for i in range(1, 10):
        lines.append('a%d: &a%d [%s]' % (i, i, ', '.join(['*a%d' % (i - 1)] * 9)))
    lines.append('mapping: *a9')
    path = write(tmp_path, '\n'.join(lines) + '\n')
    started = time.monotonic()
    with pytest.raises(Oops, match='anchors and aliases are not allowed') as info:
        load_yaml(path, Oops)
    # Generous, for a busy machine: an expansion of 9**10 items would take far longer.
    assert time.monotonic() - started < 10.0
    assert len(str(info.value)) < 300


def test_missing_and_unparsable_files_name_the_file(tmp_path):
    with pytest.raises(Oops, match='missing.yaml: cannot read the map: No such file'):
        load_yaml(str(tmp_path / 'missing.yaml'), Oops, 'the map')
    with pytest.raises(Oops, match='config.yaml: not valid YAML'):
        load_yaml(write(tmp_path, 'a: [1, 2\n'), Oops)
    binary = tmp_path / 'binary.yaml'
    binary.write_bytes(b'a: \xff\xfe\n')
    with pytest.raises(Oops, match='binary.yaml: not UTF-8 text'):
        load_yaml(str(binary), Oops)


def test_brief_cuts_long_values_and_stays_fast():
    started = time.monotonic()
    text = brief(list(range(10 ** 6)))
    assert time.monotonic() - started < 10.0  # generous, for a busy machine: a quadratic cut is far slower
    assert len(text) == 80 and text.startswith('[0, 1, 2') and text.endswith('...')
    assert brief('x' * 10 ** 6).endswith('...') and len(brief('x' * 10 ** 6)) == 80
    assert brief({'a': [1, 2]}) == "{'a': [1, 2]}" and brief(0.5) == '0.5'
    loop = []
    loop.append(loop)
    assert brief(loop) == '[...]'


def test_parameter_errors_cut_huge_values():
    from sk_tracking.core.params import MISSING, ParameterError, Params, parse_enable, parse_float
    huge = 'x' * 10 ** 6
    params = Params(lambda name: huge if name == 'p' else MISSING)
    for call in (lambda: parse_enable(huge, 'p'), lambda: parse_float(huge, 'p'), lambda: params.text('q', 5),
                 lambda: params.text('p', choices=('a', 'b')), lambda: params.integer('p', 0)):
        with pytest.raises(ParameterError, match='parameter [pq] ') as info:
            call()
        assert len(str(info.value)) < 200
