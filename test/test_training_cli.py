"""``python -m sk_tracking train / predict / models``."""

import json
import os
import subprocess
import sys

import pytest
import synthetic
from media import SHARED_MEDIA, shared

from sk_tracking.cli import main
from sk_tracking.learning.bundle import load
from sk_tracking.learning.models_folder import models_dir

FAST = ['--set', 'rf.n_estimators=5', '--set', 'gb.n_estimators=5', '--no-progress']


@pytest.fixture
def project(tmp_path):
    data_dir = str(tmp_path / 'data')
    os.makedirs(data_dir)
    return data_dir, synthetic.write_project(data_dir, n_sources=0)


def test_train_prints_the_table_and_writes_bundle_png_and_report(project, capsys):
    data_dir, csv = project
    report = os.path.join(data_dir, 'report.json')
    assert main(['train', '--csv', csv, '--data-dir', data_dir, '--report-json', report] + FAST) == 0
    out = capsys.readouterr().out
    for algo in ('lr', 'rc', 'rf', 'gb'):
        assert '\n%-4s  ' % algo in out
    with open(report) as f:
        doc = json.load(f)
    assert list(doc) == ['algorithms', 'chosen', 'classes', 'n_train', 'n_test', 'selection']
    assert set(doc['algorithms']) == {'lr', 'rc', 'rf', 'gb'}
    assert 'chosen: %s' % doc['chosen'] in out
    bundle = load('demo', data_dir)
    assert bundle.metrics['algorithm'] == doc['chosen']
    assert bundle.metrics['settings']['params']['gb'] == {'n_estimators': 5}
    assert os.path.isfile(os.path.join(models_dir(data_dir), 'demo.confusion.png'))


def test_train_with_cv_and_out_path(project, capsys):
    data_dir, csv = project
    out = os.path.join(data_dir, 'models', 'custom.skbundle')
    assert main(['train', '--csv', csv, '--data-dir', data_dir, '--out', out, '--algorithms', 'lr,rc',
                 '--cv', '3', '--confusion-png', ''] + FAST) == 0
    assert 'cv_mean' in capsys.readouterr().out
    assert len(load('custom', data_dir).metrics['cv_accuracy']) == 3
    assert not os.path.exists(os.path.join(data_dir, 'models', 'custom.confusion.png'))


def test_train_errors_are_reported_without_a_traceback(project, capsys):
    data_dir, csv = project
    hand_csv = synthetic.write_project(data_dir, name='hand', layout=synthetic.Layout(('left_hand',)),
                                       with_metadata=False)
    assert main(['train', '--csv', hand_csv, '--data-dir', data_dir] + FAST) == 2
    assert 'fit several layouts' in capsys.readouterr().err
    assert main(['train', '--csv', hand_csv, '--parts', 'left_hand', '--data-dir', data_dir,
                 '--algorithms', 'lr'] + FAST) == 0
    assert main(['train', '--csv', csv, '--algorithms', 'svm', '--data-dir', data_dir]) == 2
    assert 'unknown algorithm svm' in capsys.readouterr().err


def test_predict_csv_prints_rows_and_accuracy_json(project, capsys):
    data_dir, csv = project
    main(['train', '--csv', csv, '--data-dir', data_dir, '--algorithms', 'lr'] + FAST)
    capsys.readouterr()
    assert main(['predict', '--model', 'demo', '--csv', csv, '--data-dir', data_dir, '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert len(doc['predictions']) == 90 and doc['accuracy'] > 0.9
    first = doc['predictions'][0]
    assert set(first) == {'row', 'name', 'probability', 'class'} and 0 <= first['probability'] <= 1
    assert main(['predict', '--model', 'demo', '--csv', csv, '--data-dir', data_dir]) == 0
    assert 'accuracy:' in capsys.readouterr().out


def test_predict_refuses_a_bundle_outside_the_data_directory(project, tmp_path, capsys):
    data_dir, csv = project
    outside = str(tmp_path / 'outside.skbundle')
    assert main(['train', '--csv', csv, '--data-dir', data_dir, '--out', outside, '--algorithms', 'lr',
                 '--allow-outside'] + FAST) == 0
    capsys.readouterr()
    assert main(['predict', '--model', outside, '--csv', csv, '--data-dir', data_dir]) == 2
    assert 'outside the data directory' in capsys.readouterr().err
    assert main(['predict', '--model', outside, '--csv', csv, '--data-dir', data_dir,
                 '--allow-outside', '--json']) == 0


def test_predict_refuses_a_csv_without_the_models_parts(project, capsys):
    data_dir, csv = project
    main(['train', '--csv', csv, '--data-dir', data_dir, '--algorithms', 'lr'] + FAST)
    hand_csv = synthetic.write_project(data_dir, name='hand', layout=synthetic.Layout(('left_hand',)))
    capsys.readouterr()
    assert main(['predict', '--model', 'demo', '--csv', hand_csv, '--data-dir', data_dir]) == 2
    err = capsys.readouterr().err
    assert 'trained on pose (33 landmarks, 132 values)' in err and 'carries left_hand' in err


def test_models_list_shows_the_bundles(project, capsys):
    data_dir, csv = project
    assert main(['models', 'list', '--data-dir', data_dir]) == 0
    assert 'no bundles' in capsys.readouterr().out
    main(['train', '--csv', csv, '--data-dir', data_dir, '--algorithms', 'lr'] + FAST)
    capsys.readouterr()
    assert main(['models', 'list', '--data-dir', data_dir, '--json']) == 0
    entries = json.loads(capsys.readouterr().out)
    assert [e['name'] for e in entries] == ['demo']
    assert entries[0]['classes'] == ['GO', 'LEFT', 'STOP'] and entries[0]['algorithm'] == 'lr'
    assert main(['models', 'list', '--data-dir', data_dir]) == 0
    assert 'demo' in capsys.readouterr().out


@pytest.mark.slow
def test_predict_on_real_photos_runs_mediapipe_and_names_each(tmp_path, capsys):
    """Trains on landmarks of the body photos, then predicts those photos from their pixels."""
    shared('body')
    import body_samples
    from sk_tracking.perception.layout import Layout
    from sk_tracking.data.dataset_writer import save_dataset
    from media import registry
    X, y, _ = body_samples.dataset_rows(SHARED_MEDIA, registry('sports2d_demo.mp4'), 10)
    data_dir = str(tmp_path)
    csv = save_dataset(os.path.join(data_dir, 'arms.csv'), X, y, Layout(('pose',)))
    assert main(['train', '--csv', csv, '--data-dir', data_dir, '--algorithms', 'lr'] + FAST) == 0
    capsys.readouterr()
    folder = tmp_path / 'photos'
    folder.mkdir()
    for label, path in body_samples.photo_paths(SHARED_MEDIA):
        os.symlink(path, str(folder / os.path.basename(path)))
    assert main(['predict', '--model', 'arms', '--data-dir', data_dir, str(folder), '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    expected = [label for label, _ in body_samples.photo_paths(SHARED_MEDIA)]
    assert [p['name'] for p in doc['predictions']] == expected


def test_module_entry_point_lists_the_new_subcommands():
    out = subprocess.run([sys.executable, '-m', 'sk_tracking', '--help'], capture_output=True, text=True,
                         check=True).stdout
    for name in ('train', 'predict', 'models'):
        assert name in out
