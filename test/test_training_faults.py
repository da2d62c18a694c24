"""``train`` on hostile input: refused with one line before anything is written, never silently.

Issue #17: a class silently dropped, outputs escaping the data directory, report paths
failing after the bundle is saved, classifier parameters crashing the fit, values like
1e308 trained on.
"""

import os

import numpy as np
import pytest
import synthetic

from sk_tracking import cli
from sk_tracking.core import paths
from sk_tracking.data import dataset_writer
from sk_tracking.learning import algorithms
from sk_tracking.learning import splits
from sk_tracking.learning import trainer
from sk_tracking.learning import training

FAST = ['--algorithms', 'lr', '--no-progress']


def train_cli(*argv):
    return cli.main(['train'] + list(argv))


def write_counts(folder, counts, name='abc'):
    """A pose project with ``counts`` rows per class (separable templates)."""
    X, y = [], []
    for i, (c, n) in enumerate(counts.items()):
        rows, _ = synthetic.rows(classes=(c,), per_class=n, seed=i)
        X.append(rows)
        y.extend([c] * n)
    path = os.path.join(folder, name + '.csv')
    dataset_writer.save_dataset(path, np.vstack(X), y, synthetic.POSE)
    return path


def models(folder):
    folder = os.path.join(folder, 'models')
    return sorted(os.listdir(folder)) if os.path.isdir(folder) else []


def test_a_class_with_one_row_is_refused_by_name_not_dropped(tmp_path, capsys):
    csv = write_counts(str(tmp_path), {'A': 20, 'B': 20, 'C': 1})
    assert train_cli('--csv', csv, '--data-dir', str(tmp_path), *FAST) == 2
    err = capsys.readouterr().err
    assert 'class C has 1 row' in err and '--drop-class' in err
    assert models(str(tmp_path)) == []


def test_drop_class_leaves_it_out_explicitly(tmp_path, capsys):
    csv = write_counts(str(tmp_path), {'A': 20, 'B': 20, 'C': 1})
    assert train_cli('--csv', csv, '--data-dir', str(tmp_path), '--drop-class', 'C', *FAST) == 0
    from sk_tracking.learning.bundle import load
    assert load('abc', str(tmp_path)).classes == ['A', 'B']
    capsys.readouterr()
    assert train_cli('--csv', csv, '--data-dir', str(tmp_path), '--drop-class', 'Z', *FAST) == 2
    assert 'cannot drop class Z' in capsys.readouterr().err


def test_a_class_missing_from_the_training_rows_is_refused():
    # Two rows of C and a split that puts both in the test set: the model would lack C.
    ds = synthetic.dataset(classes=('A', 'B'), per_class=20)
    X = np.vstack([ds.X, ds.X[:2] + 0.3])
    y = np.concatenate([ds.y, ['C', 'C']])
    data = ds._replace(X=X, y=y)
    for seed in range(200):
        split = splits.split_dataset(data, random_state=seed, mode='random')
        if not set(y[split.train]) >= {'C'}:
            break
    else:
        pytest.skip('no seed puts both C rows in the test set')
    with pytest.raises(algorithms.TrainingError, match='no row of class C in the training rows'):
        training.train(data, algorithms='lr', random_state=seed, split='random')


@pytest.mark.parametrize('setting, match', [
    ('rc.foo=1', "rc \\(RidgeClassifier\\) parameters foo=1: .*foo"),
    ('rc.alpha=-5', "rc \\(RidgeClassifier\\) parameters alpha=-5: .*alpha"),
    ('lr.C=0', 'lr .* C=0'),
    ('gb.n_estimators="many"', 'gb .* n_estimators'),
])
def test_classifier_parameters_are_checked_before_any_fit(tmp_path, capsys, setting, match):
    csv = synthetic.write_project(str(tmp_path))
    algo = setting.split('.')[0]
    assert train_cli('--csv', csv, '--data-dir', str(tmp_path), '--algorithms', algo, '--no-progress',
                     '--set', setting) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and 'Traceback' not in err
    import re
    assert re.search(match, err), err
    assert models(str(tmp_path)) == []


@pytest.mark.parametrize('option, value, match', [
    ('--out', '/etc/sk_x', 'bundle path .* outside the data directory'),
    ('--out', '../outside/x', 'bundle path .* outside the data directory'),
    ('--report-json', 'DIR', 'report JSON path .* is a folder'),
    ('--confusion-png', '/nonexistent/x.png', 'confusion matrix PNG path .* outside the data directory'),
    ('--report-json', 'afile/r.json', 'report JSON path .*/afile is not a folder'),
])
def test_output_paths_are_checked_before_training_and_leave_nothing(tmp_path, capsys, option, value, match):
    data = tmp_path / 'data'
    data.mkdir()
    (data / 'DIR').mkdir()
    (data / 'afile').write_text('')
    csv = synthetic.write_project(str(data))
    assert train_cli('--csv', csv, '--data-dir', str(data), option, value, *FAST) == 2
    err = capsys.readouterr().err
    import re
    assert re.search(match, err), err
    assert models(str(data)) == [] and not os.path.exists(str(tmp_path / 'outside'))


def test_outside_paths_are_written_when_allowed(tmp_path, capsys):
    data = tmp_path / 'data'
    data.mkdir()
    csv = synthetic.write_project(str(data))
    report = tmp_path / 'elsewhere' / 'r.json'
    assert train_cli('--csv', csv, '--data-dir', str(data), '--report-json', str(report), '--allow-outside',
                     *FAST) == 0
    assert report.exists()
    capsys.readouterr()


def test_a_symlinked_models_folder_pointing_outside_is_refused(tmp_path, capsys):
    data = tmp_path / 'data'
    data.mkdir()
    (tmp_path / 'elsewhere').mkdir()
    (data / 'models').symlink_to(tmp_path / 'elsewhere')
    csv = synthetic.write_project(str(data))
    assert train_cli('--csv', csv, '--data-dir', str(data), *FAST) == 2
    assert 'outside the data directory' in capsys.readouterr().err
    assert os.listdir(tmp_path / 'elsewhere') == []


def test_a_data_dir_that_is_a_file_is_one_line(tmp_path, capsys):
    csv = synthetic.write_project(str(tmp_path))
    assert train_cli('--csv', csv, '--data-dir', csv, *FAST) == 2
    err = capsys.readouterr().err
    assert 'is not a folder' in err and len(err.strip().splitlines()) == 1


def test_a_failed_report_write_after_the_bundle_leaves_nothing_new(tmp_path, monkeypatch):
    csv = synthetic.write_project(str(tmp_path))
    real = paths.atomic_write_bytes

    def fail_on_report(path, data):
        if path.endswith('.json'):
            raise paths.WriteError('cannot write %s: No space left on device' % path)
        return real(path, data)
    monkeypatch.setattr(paths, 'atomic_write_bytes', fail_on_report)
    with pytest.raises(paths.WriteError):
        trainer.train_to_bundle(csv, str(tmp_path), report_json='r.json', algorithms='lr')
    assert models(str(tmp_path)) == []  # neither the bundle nor the PNG stays
    assert cli.main(['train', '--csv', csv, '--data-dir', str(tmp_path), '--report-json', 'r.json'] + FAST) == 1


def test_values_like_1e308_are_refused_by_train_with_line_and_column(tmp_path, capsys):
    csv = synthetic.write_project(str(tmp_path))
    lines = open(csv).read().splitlines()
    cells = lines[7].split(',')
    cells[3] = '1e308'  # z1
    lines[7] = ','.join(cells)
    open(csv, 'w').write('\n'.join(lines) + '\n')
    assert cli.main(['dataset', 'validate', csv]) == 1
    assert "%s:8: column z1 is '1e308', out of range" % csv in capsys.readouterr().out
    assert train_cli('--csv', csv, '--data-dir', str(tmp_path), *FAST) == 2
    assert "line 8: column z1 is '1e308', out of range" in capsys.readouterr().err
    assert models(str(tmp_path)) == []


def test_a_non_utf8_csv_is_one_line_for_info_validate_and_train(tmp_path, capsys):
    csv = synthetic.write_project(str(tmp_path))
    data = open(csv, 'rb').read().split(b'\n')
    data[5] = b'\xff' + data[5][1:]
    open(csv, 'wb').write(b'\n'.join(data))
    assert cli.main(['dataset', 'info', csv]) == 2
    assert 'line 6: byte 0xff is not UTF-8' in capsys.readouterr().err
    assert cli.main(['dataset', 'validate', csv]) == 1
    assert ':6: byte 0xff is not UTF-8' in capsys.readouterr().out
    assert train_cli('--csv', csv, '--data-dir', str(tmp_path), *FAST) == 2
    assert 'line 6: byte 0xff is not UTF-8' in capsys.readouterr().err


def test_a_csv_with_a_bom_trains_and_validates_alike(tmp_path, capsys):
    csv = synthetic.write_project(str(tmp_path), n_sources=2)
    data = open(csv, 'rb').read()
    open(csv, 'wb').write(b'\xef\xbb\xbf' + data)
    assert cli.main(['dataset', 'validate', csv]) == 0
    assert cli.main(['dataset', 'info', csv]) == 0
    assert train_cli('--csv', csv, '--data-dir', str(tmp_path), *FAST) == 0
    capsys.readouterr()


def test_a_torn_last_line_is_one_warning_line_and_the_rest_trains(tmp_path, capsys):
    csv = synthetic.write_project(str(tmp_path), n_sources=2)
    with open(csv, 'a') as f:
        f.write('GO,0.5,0.4,0.')
    assert train_cli('--csv', csv, '--data-dir', str(tmp_path), *FAST) == 0
    err = capsys.readouterr().err
    assert 'warning: %s: line 92: partial last line' % csv in err
    assert 'DatasetWarning' not in err
