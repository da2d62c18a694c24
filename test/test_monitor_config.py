"""The demo monitor's parameters (sk_tracking.demo.monitor_config): declared once, read
once, a relative out_dir in ROS_HOME, the model's figures from their JSON files, every
bad value named."""

import json
import math

import pytest

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.demo.monitor_config import MONITOR_PARAMETERS, monitor_config

TRAIN_REPORT = {'chosen': 'lr', 'n_test': 40, 'algorithms': {'lr': {'accuracy': 0.95}}}
HELD_BACK = {'accuracy': 0.9, 'scored': 20, 'right': 18, 'nobody': 3}


def lookup_of(values):
    return lambda name: values.get(name, MISSING)


def test_defaults_are_the_declarations_and_out_dir_goes_in_ros_home(tmp_path):
    config = monitor_config(lookup_of({}), str(tmp_path))
    assert config.out_dir == str(tmp_path / 'demo_results')
    assert (config.idle_end_s, config.max_duration_s, config.max_frames_saved, config.ignore_before_s) == \
        tuple(MONITOR_PARAMETERS.default(n) for n in ('idle_end_s', 'max_duration_s', 'max_frames_saved',
                                                      'ignore_before_s'))
    assert config.intro_lines == [] and config.model == {}
    assert monitor_config(lookup_of({'out_dir': '/abs/run'}), str(tmp_path)).out_dir == '/abs/run'


def test_max_duration_may_be_infinite_and_intro_lines_are_text(tmp_path):
    config = monitor_config(lookup_of({'max_duration_s': math.inf, 'intro_lines': ['a', 2]}), str(tmp_path))
    assert config.max_duration_s == math.inf and config.intro_lines == ['a', '2']


def test_the_models_figures_come_from_the_train_report_and_held_back_files(tmp_path):
    report, held = tmp_path / 'report.json', tmp_path / 'held.json'
    report.write_text(json.dumps(TRAIN_REPORT))
    held.write_text(json.dumps(HELD_BACK))
    config = monitor_config(lookup_of({'train_report': str(report), 'held_back': str(held)}), str(tmp_path))
    assert config.model['training_accuracy'] == 0.95 and config.model['held_back_frames'] == 20


@pytest.mark.parametrize('values, name', [
    ({'idle_end_s': 0}, 'idle_end_s'), ({'idle_end_s': math.inf}, 'idle_end_s'),
    ({'max_duration_s': 0.5}, 'max_duration_s'), ({'max_frames_saved': 2.5}, 'max_frames_saved'),
    ({'ignore_before_s': -1}, 'ignore_before_s'), ({'intro_lines': 'one line'}, 'intro_lines'),
    ({'out_dir': 5}, 'out_dir'), ({'end_launch': 'maybe'}, 'end_launch'),
    ({'train_report': '/nonexistent/report.json'}, 'train_report'),
    ({'held_back': '/nonexistent/held.json'}, 'held_back')])
def test_a_bad_parameter_is_named(tmp_path, values, name):
    with pytest.raises(ParameterError, match='^parameter %s' % name):
        monitor_config(lookup_of(values), str(tmp_path))


def test_documents_that_are_not_a_report_name_both_parameters(tmp_path):
    report = tmp_path / 'report.json'
    report.write_text(json.dumps({'chosen': 'lr'}))
    with pytest.raises(ParameterError, match='^parameters train_report/held_back: not a train report'):
        monitor_config(lookup_of({'train_report': str(report)}), str(tmp_path))
    report.write_text('{not json')
    with pytest.raises(ParameterError, match='^parameter train_report: .*report.json cannot be read as JSON'):
        monitor_config(lookup_of({'train_report': str(report)}), str(tmp_path))
