"""The trainer's parameters, and the detector and train launch files."""

import os
import subprocess

import pytest

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.learning.trainer_config import trainer_config

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def lookup(values):
    return lambda name: values.get(name, MISSING)


def test_trainer_config_defaults_are_the_reports(tmp_path):
    config = trainer_config(lookup({'csv': 'demo.csv', 'data_dir': str(tmp_path)}))
    assert config.csv == os.path.join(str(tmp_path), 'demo.csv')
    assert config.algorithms == ('lr', 'rc', 'rf', 'gb')
    assert (config.test_size, config.random_state, config.split, config.cv_folds) == (0.3, 1234, 'auto', 0)
    assert config.out == os.path.join(str(tmp_path), 'models', 'demo.skbundle')
    assert config.confusion_png == os.path.join(str(tmp_path), 'models', 'demo.confusion.png')
    assert config.report_json is None and config.features == 'normalised'
    assert config.allow_outside_data_dir is False
    assert config.drop_empty is False
    assert trainer_config(lookup({'csv': 'demo.csv', 'data_dir': str(tmp_path), 'drop_empty': True})).drop_empty


@pytest.mark.parametrize('values, text', [
    ({}, 'parameter csv is required'),
    ({'csv': 'a.csv', 'algorithms': 'lr,svm'}, 'parameter algorithms'),
    ({'csv': 'a.csv', 'algorithms': 1}, 'parameter algorithms must be a comma list of algorithm names, got 1'),
    ({'csv': 'a.csv', 'algorithms': None}, 'parameter algorithms must be a comma list'),
    ({'csv': 'a.csv', 'features': 'polar'}, 'parameter features'),
    ({'csv': 'a.csv', 'split': 'halves'}, 'parameter split'),
    ({'csv': 'a.csv', 'test_size': 1.5}, 'parameter test_size'),
    ({'csv': 'a.csv', 'cv_folds': 1}, 'parameter cv_folds'),
    ({'csv': 'a.csv', 'random_state': -1}, 'parameter random_state'),
    ({'csv': 'a.csv', 'parts': 'tail'}, 'parameter parts'),
    ({'csv': 'a.csv', 'out': '../outside/x'}, 'parameter out: .*outside the data directory'),
    ({'csv': 'a.csv', 'out': '/etc/x'}, 'parameter out: .*outside the data directory'),
    ({'csv': 'a.csv', 'report_json': '../r.json'}, 'parameter report_json: .*outside'),
    ({'csv': 'a.csv', 'confusion_png': '/nonexistent/x.png'}, 'parameter confusion_png: .*outside'),
    ({'csv': 'a.csv', 'allow_outside_data_dir': 'maybe'}, 'allow_outside_data_dir'),
    ({'csv': 'a.csv', 'drop_empty': 'maybe'}, 'parameter drop_empty'),
])
def test_trainer_config_names_bad_parameters(values, text, tmp_path):
    values = dict(values, data_dir=str(tmp_path / 'data'))
    with pytest.raises(ParameterError, match=text):
        trainer_config(lookup(values))


def test_trainer_config_refuses_a_report_path_that_is_a_folder_or_a_data_dir_that_is_a_file(tmp_path):
    (tmp_path / 'reports').mkdir()
    with pytest.raises(ParameterError, match='parameter report_json: .*is a folder'):
        trainer_config(lookup({'csv': 'a.csv', 'data_dir': str(tmp_path), 'report_json': 'reports'}))
    (tmp_path / 'file').write_text('')
    with pytest.raises(ParameterError, match='parameter data_dir: .*is not a folder'):
        trainer_config(lookup({'csv': 'a.csv', 'data_dir': str(tmp_path / 'file')}))


def test_trainer_config_accepts_outside_paths_when_allowed(tmp_path):
    config = trainer_config(lookup({'csv': 'a.csv', 'data_dir': str(tmp_path / 'data'), 'out': str(tmp_path / 'x'),
                                    'allow_outside_data_dir': True, 'confusion_png': 'none'}))
    assert config.out == str(tmp_path / 'x.skbundle') and config.confusion_png == ''


def dump_params(launch, *args):
    out = subprocess.run(['roslaunch', '--dump-params', os.path.join(ROOT, 'launch', launch)] + list(args),
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_detector_launch_passes_every_parameter():
    text = dump_params('detector.launch', 'model:=arms', 'thresholds:={RIGHT: 0.6}', 'smoothing_frames:=3')
    for line in ('/detector/model: arms', '/detector/smoothing_frames: 3', '/detector/threshold: 0.7',
                 'RIGHT: 0.6', '/detector/actions:', '/detector/data_dir: ~/.ros/sk_tracking'):
        assert line in text, text


def test_train_launch_passes_every_parameter():
    text = dump_params('train.launch', 'csv:=demo.csv', 'cv_folds:=3', 'confusion_png:=none')
    for line in ('/trainer/csv: demo.csv', '/trainer/cv_folds: 3', '/trainer/random_state: 1234',
                 '/trainer/algorithms: lr,rc,rf,gb', '/trainer/test_size: 0.3',
                 '/trainer/confusion_png: none', '/trainer/allow_outside_data_dir: false'):
        assert line in text, text
