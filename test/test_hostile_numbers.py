"""Hostile numbers and nesting on the command line and in data files: one line, exit 2.

Each case used to end in a traceback (a ValueError deep in scikit-learn or numpy, a
ZeroDivisionError, a RecursionError) or in work that never finished; each now stops at
its bound with one line naming what is wrong (issue #26).
"""

import json
import os
import time

import motion_models as mm
import motion_synthetic as ms
import numpy as np
import pytest
import synthetic

from sk_tracking import cli
from sk_tracking.data.dataset_writer import save_dataset
from sk_tracking.perception.layout import Layout


def run_cli(capsys, *argv):
    code = cli.main([str(a) for a in argv])
    out = capsys.readouterr()
    lines = [line for line in out.err.splitlines() if line.strip()]
    return code, lines, out.out


def _recording_csv(folder):
    """A per-frame right-hand project augment can work on (see test_augment.py)."""
    recordings = mm.seed_recordings(ms.synthetic_hand())
    X, y, sources = [], [], []
    for rec in recordings:
        sources.append({'name': rec.name, 'first_row': len(y), 'n_rows': len(rec.frames)})
        X.extend(f.ravel() for f in rec.frames)
        y.extend([rec.label] * len(rec.frames))
    csv_path = os.path.join(folder, 'takes.csv')
    save_dataset(csv_path, np.asarray(X), y, Layout(('right_hand',)))
    with open(os.path.join(folder, 'takes.json'), 'w') as f:
        json.dump({'format': 1, 'project': 'takes', 'parts': ['right_hand'], 'sources': sources}, f)
    return csv_path


# --- seeds and random states: 32-bit unsigned ----------------------------------------

@pytest.mark.parametrize('value', ['-1', '99999999999999999999', '4294967296'])
def test_train_random_state_out_of_32_bits_is_one_line(tmp_path, capsys, value):
    csv = synthetic.write_project(str(tmp_path), name='proj')
    code, lines, out = run_cli(capsys, 'train', '--csv', csv, '--data-dir', tmp_path, '--algorithms', 'lr',
                          '--random-state', value, '--no-progress')
    assert code == 2 and len(lines) == 1, lines
    assert 'random state must be a whole number in [0, 4294967295]' in lines[0]


def test_train_random_state_at_the_top_of_the_range_trains(tmp_path, capsys):
    csv = synthetic.write_project(str(tmp_path), name='proj')
    code, lines, out = run_cli(capsys, 'train', '--csv', csv, '--data-dir', tmp_path, '--algorithms', 'lr',
                          '--random-state', 2 ** 32 - 1, '--no-progress')
    assert code == 0, lines


def test_trainer_node_random_state_is_bounded_too():
    from sk_tracking.core.params import MISSING, ParameterError
    from sk_tracking.learning.trainer_config import trainer_config
    values = {'csv': 'x.csv', 'random_state': 2 ** 32}
    with pytest.raises(ParameterError, match='parameter random_state must be a whole number <= 4294967295, got 4294967296'):
        trainer_config(lambda name: values.get(name, MISSING))


@pytest.mark.parametrize('argv, says', [
    (['--seed', '-1'], '--seed must be a whole number in [0, 4294967295], got -1'),
    (['--seed', '4294967296'], '--seed must be a whole number in [0, 4294967295]'),
    (['--fps', 'inf'], '--fps and --window-s must be finite and > 0'),
    (['--window-s', 'inf'], '--fps and --window-s must be finite and > 0'),
    (['--fps', 'nan'], '--fps and --window-s must be finite and > 0'),
])
def test_augment_seed_and_fps_out_of_bounds_are_one_line(tmp_path, capsys, argv, says):
    csv = _recording_csv(str(tmp_path))
    code, lines, out = run_cli(capsys, 'augment', '--input', csv, '--project', 'moves', '--data-dir', tmp_path / 'data',
                          '--samples', '2', *argv)
    assert code == 2 and len(lines) == 1 and says in lines[0], lines
    assert not os.path.exists(str(tmp_path / 'data' / 'moves.csv'))


# --- metadata nested 200,000 deep ------------------------------------------------------

@pytest.fixture
def deep_project(tmp_path):
    csv = synthetic.write_project(str(tmp_path), name='proj')
    with open(str(tmp_path / 'proj.json'), 'w') as f:
        f.write('{"format": 1, "sources": ' + '[' * 200000 + ']' * 200000 + '}')
    return csv


@pytest.fixture(scope='module')
def pose_bundle(tmp_path_factory):
    from sk_tracking.learning.bundle import Bundle
    from sk_tracking.learning.models_folder import models_dir
    from sk_tracking.learning.training import train
    data_dir = str(tmp_path_factory.mktemp('models_data'))
    Bundle.from_training(train(synthetic.dataset(), algorithms='lr')).save(os.path.join(models_dir(data_dir), 'pose'))
    return data_dir


def _argv(command, csv, tmp_path, pose_bundle):
    return {
        'dataset info': ['dataset', 'info', csv],
        'dataset validate': ['dataset', 'validate', csv],
        'train': ['train', '--csv', csv, '--data-dir', tmp_path, '--algorithms', 'lr', '--no-progress'],
        'predict --csv': ['predict', '--model', 'pose', '--data-dir', pose_bundle, '--csv', csv],
        'augment': ['augment', '--input', csv, '--project', 'moves', '--data-dir', tmp_path / 'data'],
        'train-motion': ['train-motion', '--csv', csv, '--data-dir', tmp_path],
    }[command]


@pytest.mark.parametrize('command', ['dataset info', 'dataset validate', 'train', 'predict --csv', 'augment',
                                     'train-motion'])
def test_metadata_nested_200000_deep_is_one_line_not_a_recursion_error(deep_project, tmp_path, capsys,
                                                                       pose_bundle, command):
    code, lines, out = run_cli(capsys, *_argv(command, deep_project, tmp_path, pose_bundle))
    # validate reports the metadata as a problem (exit 1, its convention for a bad file);
    # the others refuse it (exit 2)
    assert code == (1 if command == 'dataset validate' else 2), lines
    text = '\n'.join(lines) + out
    assert 'nest 200001 deep, more than the 64 allowed' in text, text  # the object, then the lists
    if command != 'dataset validate':
        assert len(lines) == 1, lines


# --- a performance: total length and segment count -----------------------------------

def _perf_video(tmp_path):
    import cv2
    path = str(tmp_path / 'clip.avi')
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*'MJPG'), 30, (32, 24))
    for _ in range(60):
        writer.write(np.zeros((24, 32, 3), np.uint8))
    writer.release()
    return path


@pytest.mark.parametrize('n_segments, play_s, says', [
    (20000, 600, '20000 segments, more than the 1000'),
    (1000, 600, 'segment 7 .*would last more than 3600 s'),
])
@pytest.mark.slow
def test_a_performance_longer_than_its_bounds_is_refused_at_once(tmp_path, n_segments, play_s, says):
    from sk_tracking.perception.performance import PerformanceError, load_performance
    _perf_video(tmp_path)
    path = tmp_path / 'perf.yaml'
    # flow style: 20,000 segments in well under the 1 MiB a config may hold
    path.write_text('video: clip.avi\nsegments:\n' + '- {from_s: 0, to_s: 1, play_s: %g}\n' % play_s * n_segments)
    t0 = time.monotonic()
    with pytest.raises(PerformanceError, match=says):
        load_performance(str(path))
    # every segment was within its own bounds: without the totals the frame plan alone
    # (360 million entries) took hours and gigabytes
    assert time.monotonic() - t0 < 30
