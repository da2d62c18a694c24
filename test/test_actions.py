"""The gesture -> action mapping: lookups with thresholds, and one clear error per bad entry."""

import os

import pytest

from sk_tracking.core.actions import KNOWN_ACTIONS, ActionMap, ActionMapError

CONFIG = os.path.join(os.path.dirname(__file__), '..', 'config', 'actions.yaml')


def make(**entries):
    return ActionMap.from_dict({'mapping': entries})


def test_shipped_config_maps_the_five_classes_with_report_thresholds():
    amap = ActionMap.from_yaml(CONFIG)
    assert set(amap.classes) == {'GO', 'BACK', 'LEFT', 'RIGHT', 'STOP'}
    assert amap.entry('RIGHT') == ('RIGHT', 0.6)
    for name in ('GO', 'BACK', 'LEFT', 'STOP'):
        assert amap.entry(name) == (name, 0.7)


def test_lookup_returns_action_at_or_above_threshold():
    amap = make(fist={'action': 'STOP', 'min_probability': 0.7})
    assert amap.lookup('fist', 0.7) == 'STOP'
    assert amap.lookup('fist', 0.95) == 'STOP'


def test_lookup_below_threshold_is_empty():
    amap = make(fist={'action': 'STOP', 'min_probability': 0.7})
    assert amap.lookup('fist', 0.69) == ''


def test_threshold_is_per_class():
    amap = ActionMap.from_yaml(CONFIG)
    assert amap.lookup('RIGHT', 0.65) == 'RIGHT'
    assert amap.lookup('LEFT', 0.65) == ''


def test_unmapped_class_and_nobody_are_empty():
    amap = make(GO={'action': 'GO'})
    assert amap.lookup('WAVE', 1.0) == ''
    assert amap.lookup('', 1.0) == ''


def test_nan_probability_is_empty():
    amap = make(GO={'action': 'GO', 'min_probability': 0.0})
    assert amap.lookup('GO', float('nan')) == ''


def test_class_name_differs_from_action():
    amap = make(open_palm={'action': 'STOP', 'min_probability': 0.5})
    assert amap.lookup('open_palm', 0.9) == 'STOP'


def test_missing_min_probability_defaults_to_0_7():
    amap = make(GO={'action': 'GO'})
    assert amap.entry('GO') == ('GO', 0.7)


def test_known_actions_cover_the_demos():
    for action in ('GO', 'BACK', 'LEFT', 'RIGHT', 'STOP', 'TAKEOFF', 'LAND', 'EMERGENCY',
                   'FLIP_L', 'FLIP_R', 'FLIP_F', 'FLIP_B', 'UP', 'DOWN', 'FORWARD',
                   'BACKWARD', 'SWAY', 'NONE'):
        assert action in KNOWN_ACTIONS
        assert make(x={'action': action}).lookup('x', 1.0) == action


# --- validation: each bad entry has its own message naming it ---------------------------

def test_unknown_action_names_entry_and_action():
    with pytest.raises(ActionMapError, match=r"entry wave: unknown action 'JUMP'"):
        make(GO={'action': 'GO'}, wave={'action': 'JUMP'})


def test_lowercase_action_is_unknown():
    with pytest.raises(ActionMapError, match=r"entry GO: unknown action 'go'"):
        make(GO={'action': 'go'})


def test_entry_not_a_dict_names_entry():
    with pytest.raises(ActionMapError, match=r'entry GO must be a dict'):
        make(GO='GO')


def test_entry_without_action_names_entry():
    with pytest.raises(ActionMapError, match=r'entry GO has no "action"'):
        make(GO={'min_probability': 0.5})


def test_unknown_key_names_entry_and_key():
    with pytest.raises(ActionMapError, match=r'entry GO has unknown key\(s\) threshold'):
        make(GO={'action': 'GO', 'threshold': 0.5})


@pytest.mark.parametrize('value', [1.5, -0.1])
def test_probability_outside_unit_interval_names_entry(value):
    with pytest.raises(ActionMapError, match=r'entry LEFT: min_probability must be in \[0, 1\]'):
        make(LEFT={'action': 'LEFT', 'min_probability': value})


@pytest.mark.parametrize('value', ['high', True, None, float('nan')])
def test_probability_not_a_number_names_entry(value):
    with pytest.raises(ActionMapError, match=r'entry LEFT: min_probability must'):
        make(LEFT={'action': 'LEFT', 'min_probability': value})


def test_document_without_mapping_key():
    with pytest.raises(ActionMapError, match=r'top-level "mapping:"'):
        ActionMap.from_dict({'GO': {'action': 'GO'}})


def test_empty_mapping():
    with pytest.raises(ActionMapError, match=r'"mapping" must be a non-empty dict'):
        ActionMap.from_dict({'mapping': {}})


def test_yaml_error_names_file(tmp_path):
    path = tmp_path / 'bad.yaml'
    path.write_text('mapping: {GO: [unclosed\n')
    with pytest.raises(ActionMapError, match=r'bad\.yaml: not valid YAML'):
        ActionMap.from_yaml(str(path))


def test_missing_file_names_file(tmp_path):
    path = tmp_path / 'absent.yaml'
    with pytest.raises(ActionMapError, match=r'absent\.yaml: cannot read the action mapping'):
        ActionMap.from_yaml(str(path))


def test_file_error_names_file_and_entry(tmp_path):
    path = tmp_path / 'map.yaml'
    path.write_text('mapping:\n  GO: {action: GO}\n  BACK: {action: REVERSE}\n')
    with pytest.raises(ActionMapError, match=r"map\.yaml: entry BACK: unknown action 'REVERSE'"):
        ActionMap.from_yaml(str(path))


def test_action_map_parameter_names_the_parameter(tmp_path):
    from sk_tracking.core.actions import action_map_parameter
    from sk_tracking.core.params import ParameterError
    assert action_map_parameter('') is None
    bad = tmp_path / 'bad.yaml'
    bad.write_text('mapping:\n  GO: {action: FLY}\n')
    with pytest.raises(ParameterError, match=r'parameter actions: .*FLY'):
        action_map_parameter(str(bad))
    good = tmp_path / 'good.yaml'
    good.write_text('mapping:\n  GO: {action: GO, min_probability: 0.5}\n')
    assert action_map_parameter(str(good)).lookup('GO', 0.6) == 'GO'


def test_config_files_name_the_file_when_unreadable_or_not_yaml(tmp_path):
    from sk_tracking.core.config_files import load_yaml

    class Oops(ValueError):
        pass
    with pytest.raises(Oops, match='missing.yaml: cannot read'):
        load_yaml(str(tmp_path / 'missing.yaml'), Oops)
    bad = tmp_path / 'bad.yaml'
    bad.write_text('mapping: [unclosed\n')
    with pytest.raises(Oops, match='bad.yaml: not valid YAML'):
        load_yaml(str(bad), Oops)
    good = tmp_path / 'good.yaml'
    good.write_text('a: 1\n')
    assert load_yaml(str(good), Oops) == {'a': 1}


# --- issue #17: maps that silently say something else -------------------------------------

def test_class_given_twice_is_refused_not_last_one_wins(tmp_path):
    path = tmp_path / 'map.yaml'
    path.write_text('mapping:\n  GO: {action: GO}\n  STOP: {action: STOP}\n  GO: {action: BACK}\n')
    with pytest.raises(ActionMapError, match=r"map\.yaml: line 4: key 'GO' appears twice"):
        ActionMap.from_yaml(str(path))


@pytest.mark.parametrize('key', ['ON', 'OFF', 'NO'])
def test_class_named_like_a_boolean_must_be_quoted(tmp_path, key):
    path = tmp_path / 'map.yaml'
    path.write_text('mapping:\n  %s: {action: STOP}\n' % key)
    with pytest.raises(ActionMapError, match='key %s reads as a boolean' % key):
        ActionMap.from_yaml(str(path))
    path.write_text('mapping:\n  "%s": {action: STOP}\n' % key)
    assert ActionMap.from_yaml(str(path)).lookup(key, 1.0) == 'STOP'


def test_aliases_in_a_map_are_refused(tmp_path):
    path = tmp_path / 'map.yaml'
    path.write_text('go: &go {action: GO}\nmapping:\n  GO: *go\n')
    with pytest.raises(ActionMapError, match='anchors and aliases are not allowed'):
        ActionMap.from_yaml(str(path))


def test_error_messages_never_format_a_huge_value():
    huge = {'action': 'GO', 'min_probability': 0.5, 'x' * 10 ** 6: 1}
    with pytest.raises(ActionMapError) as info:
        make(GO=huge)
    assert len(str(info.value)) < 400
    with pytest.raises(ActionMapError) as info:
        ActionMap.from_dict({'mapping': list(range(10 ** 6))})
    assert len(str(info.value)) < 400
    with pytest.raises(ActionMapError) as info:
        make(GO={'action': 'GO' * 10 ** 5})
    assert len(str(info.value)) < 600


def test_map_keys_are_checked_against_the_model_classes():
    from sk_tracking.core.actions import check_mapped_classes
    from sk_tracking.core.params import ParameterError
    amap = make(GO={'action': 'GO'}, STOP={'action': 'STOP'}, LEFT={'action': 'LEFT'})
    check_mapped_classes(amap, ('GO', 'STOP', 'LEFT', 'RIGHT'))  # unmapped RIGHT is fine
    check_mapped_classes(None, ('GO',))
    with pytest.raises(ParameterError, match=r"parameter actions: the map has class\(es\) STOP, LEFT that the model "
                                             r"does not have; the model's classes: GO, go_fast"):
        check_mapped_classes(amap, ('GO', 'go_fast'))
    assert amap.unknown_classes(['GO']) == ('STOP', 'LEFT')
