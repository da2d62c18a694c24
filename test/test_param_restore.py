"""Putting /use_sim_time back when its launch ends: the bookkeeping (sk_tracking.core.param_restore)."""

import pytest

from sk_tracking.core.param_restore import (DELETE, KEEP, SET, UNKNOWN, UNSET, Saved, decode_saved,
                                            encode_saved, restore_action, restore_config)
from sk_tracking.core.params import MISSING, ParameterError


@pytest.mark.parametrize('present, value', [(False, None), (True, True), (True, False), (True, 1),
                                            (True, 'true'), (True, 0.5), (True, [1, 'a']), (True, {'a': {'b': 2}})])
def test_a_recorded_value_reads_back_as_it_was(present, value):
    text = encode_saved(present, value)
    assert '\n' not in text
    saved = decode_saved(text + '\n')  # a command parameter ends with the command's newline
    assert saved == Saved(present, value)
    assert type(saved.value) is type(value)  # true stays a bool, 1 an int


def test_unset_is_its_own_word_and_a_value_json_cannot_carry_is_unknown():
    assert encode_saved(False) == UNSET
    assert decode_saved(encode_saved(True, 'unset')) == Saved(True, 'unset')  # the string, not "unset"
    assert encode_saved(True, float('inf')) == UNKNOWN
    assert encode_saved(True, b'\x00') == UNKNOWN
    assert decode_saved(UNKNOWN) == Saved(None, None)


@pytest.mark.parametrize('text', ['', 'true', 'value:', 'value:{', 'value:NaN', 'value:[Infinity]', 'gone',
                                  'value:' + '[' * 100000, 3, None])
def test_a_malformed_record_is_refused_naming_the_parameter(text):
    with pytest.raises(ParameterError, match='parameter previous'):
        decode_saved(text)


def test_it_was_unset_so_it_is_deleted_again():
    assert restore_action(Saved(False, None), True, Saved(True, True)) == (DELETE, None)


def test_it_held_a_value_so_that_value_comes_back():
    assert restore_action(Saved(True, False), True, Saved(True, True)) == (SET, False)
    assert restore_action(Saved(True, True), False, Saved(True, False)) == (SET, True)


def test_a_change_made_since_the_launch_set_it_is_left_alone():
    # another launch ended first and put back its own previous value, or a user changed it
    assert restore_action(Saved(False, None), True, Saved(False, None)) == (KEEP, None)
    assert restore_action(Saved(True, True), False, Saved(True, True)) == (KEEP, None)
    # 1 is not true: rospy reads only a true bool as "use sim time"
    assert restore_action(Saved(False, None), True, Saved(True, 1)) == (KEEP, None)


def test_an_unknown_old_value_is_never_overwritten():
    assert restore_action(Saved(None, None), True, Saved(True, True)) == (KEEP, None)


def test_two_launches_setting_true_leave_it_unset_whichever_ends_first():
    first_saw, second_saw = Saved(False, None), Saved(True, True)  # the second started while the first ran
    for order in ((first_saw, second_saw), (second_saw, first_saw)):
        state = Saved(True, True)
        for previous in order:
            action, value = restore_action(previous, True, state)
            state = {KEEP: state, DELETE: Saved(False, None), SET: Saved(True, value)}[action]
        assert state == Saved(False, None), order


def lookup_of(values):
    return lambda name: values.get(name, MISSING)


def test_the_node_needs_both_parameters_and_names_a_bad_one():
    assert restore_config(lookup_of({'previous': 'unset', 'value': True})) == (Saved(False, None), True)
    assert restore_config(lookup_of({'previous': 'value:false', 'value': 'false'})) == (Saved(True, False), False)
    with pytest.raises(ParameterError, match='parameter previous'):
        restore_config(lookup_of({'value': True}))
    with pytest.raises(ParameterError, match='parameter value'):
        restore_config(lookup_of({'previous': 'unset'}))
    with pytest.raises(ParameterError, match='parameter value'):
        restore_config(lookup_of({'previous': 'unset', 'value': [1]}))
