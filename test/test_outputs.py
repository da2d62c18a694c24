"""An output never replaces an input, a project's file or another model (issue #26, part 1).

Every command and node that writes asks one function before any work,
``sk_tracking.data.project.check_outputs``: each case here is one the hostile-input trial
found (the dataset replaced by a JSON report, its metadata by a PNG, another model by a
report, 40 recorded rows by 400 generated windows, a hidden ``DIR/.skbundle``), refused
in one line with exit 2 and every file left byte for byte.
"""

import json
import os
import re

import pytest

import synthetic
from sk_tracking import cli
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.data import project
from sk_tracking.learning.trainer_config import trainer_config


def snapshot(folder):
    """{relative path: bytes} of every file under ``folder``."""
    out = {}
    for root, _, files in os.walk(str(folder)):
        for name in files:
            path = os.path.join(root, name)
            with open(path, 'rb') as f:
                out[os.path.relpath(path, str(folder))] = f.read()
    return out


def run(argv, capsys):
    code = cli.main(argv)
    return code, capsys.readouterr().err


@pytest.fixture
def data(tmp_path):
    """A data directory with two projects (p, q) and a bundle trained on q."""
    folder = tmp_path / 'data'
    folder.mkdir()
    synthetic.write_project(str(folder), 'p', per_class=20)
    synthetic.write_project(str(folder), 'q', per_class=20, seed=1)
    assert cli.main(['train', '--csv', str(folder / 'q.csv'), '--data-dir', str(folder), '--algorithms', 'lr',
                     '--no-progress']) == 0
    return folder


def train_argv(data, *extra):
    return ['train', '--csv', str(data / 'p.csv'), '--data-dir', str(data), '--algorithms', 'lr',
            '--no-progress'] + list(extra)


@pytest.mark.parametrize('extra, pattern', [
    (['--report-json', 'p.csv'], r'report JSON path .*p\.csv is an input of this run'),
    (['--report-json', 'p.json'], r'report JSON path .*p\.json is an input of this run'),
    (['--confusion-png', 'p.json'], r'confusion matrix PNG path .*p\.json is an input of this run'),
    (['--report-json', 'q.csv'], r'report JSON path .*q\.csv is the dataset of project q'),
    (['--confusion-png', 'q.json'], r'confusion matrix PNG path .*q\.json is the metadata of project q'),
    (['--report-json', 'models/q.skbundle'], r'report JSON path .*q\.skbundle is a model bundle'),
    (['--confusion-png', 'models/q.skbundle'], r'confusion matrix PNG path .*q\.skbundle is a model bundle'),
    (['--out', 'models/q'], r'bundle path .*q\.skbundle is the bundle of another model: give --replace'),
    (['--out', 'models/'], r'bundle path .*models/ names a folder, not a file'),
    (['--out', 'models/.skbundle'], r'hidden file name'),
    (['--report-json', 'r.json', '--confusion-png', 'r.json'], r'are the same file'),
])
def test_train_refuses_an_output_on_an_input_a_project_or_another_model(data, capsys, extra, pattern):
    before = snapshot(data)
    code, err = run(train_argv(data, *extra), capsys)
    assert code == 2, err
    assert len(err.strip().splitlines()) == 1 and 'Traceback' not in err
    assert re.search(pattern, err), err
    assert snapshot(data) == before  # nothing trained, nothing written


def test_a_hard_link_to_the_dataset_is_the_dataset(data, capsys):
    os.link(str(data / 'p.csv'), str(data.parent / 'link.csv'))
    code, err = run(train_argv(data, '--report-json', str(data.parent / 'link.csv'), '--allow-outside'), capsys)
    assert code == 2 and 'is an input of this run' in err, err


def test_train_replaces_its_own_model_and_another_only_with_replace(data, capsys):
    code, err = run(train_argv(data), capsys)  # first bundle of p
    assert code == 0, err
    code, err = run(train_argv(data), capsys)  # p retrained: its own bundle is replaced
    assert code == 0, err
    code, err = run(train_argv(data, '--out', 'models/q', '--replace'), capsys)
    assert code == 0, err
    from sk_tracking.learning.bundle_format import read_meta
    assert read_meta(str(data / 'models' / 'q.skbundle'))['source'] == str(data / 'p.csv')


def test_a_report_written_before_is_replaced_by_the_next_run(data, capsys):
    assert run(train_argv(data, '--report-json', 'report.json'), capsys)[0] == 0
    code, err = run(train_argv(data, '--report-json', 'report.json'), capsys)
    assert code == 0, err  # a report is not a project's metadata


def node_config(data, **params):
    params = dict({'csv': 'p.csv', 'data_dir': str(data)}, **params)
    return trainer_config(lambda name: params.get(name, MISSING))


@pytest.mark.parametrize('params, pattern', [
    ({'confusion_png': 'p.json'}, r'^parameter confusion_png: .*p\.json is an input of this run'),
    ({'confusion_png': 'q.csv'}, r'^parameter confusion_png: .*q\.csv is the dataset of project q'),
    ({'report_json': 'p.csv'}, r'^parameter report_json: .*p\.csv is an input of this run'),
    ({'report_json': 'models/q.skbundle'}, r'^parameter report_json: .*is a model bundle'),
    ({'out': 'models/q'}, r'^parameter out: .*the bundle of another model: give replace:=true'),
    ({'out': 'models/'}, r'^parameter out: .*names a folder'),
])
def test_the_trainer_node_refuses_the_same_outputs_as_a_bad_parameter(data, params, pattern):
    before = snapshot(data)
    with pytest.raises(ParameterError, match=pattern):
        node_config(data, **params)
    assert snapshot(data) == before


def test_the_trainer_node_replaces_another_model_with_replace(data):
    config = node_config(data, out='models/q', replace=True)
    assert config.replace and config.out == str(data / 'models' / 'q.skbundle')


def test_train_motion_refuses_another_model_and_a_folder(data, capsys):
    for extra, pattern in ((['--out', 'models/q'], 'the bundle of another model'),
                           (['--out', 'models/'], 'names a folder')):
        code, err = run(['train-motion', '--csv', str(data / 'p.csv'), '--data-dir', str(data)] + extra, capsys)
        assert code == 2 and pattern in err and len(err.strip().splitlines()) == 1, err


def recorded_takes(folder):
    from test_paths import _recorded_takes
    return _recorded_takes(folder)


def test_augment_never_writes_into_the_project_it_reads(tmp_path, capsys):
    takes = recorded_takes(tmp_path)
    before = snapshot(tmp_path)
    code, err = run(['augment', '--input', takes, '--project', 'takes', '--data-dir', str(tmp_path),
                     '--samples', '2'], capsys)
    assert code == 2 and 'is an input of this run' in err and len(err.strip().splitlines()) == 1, err
    assert snapshot(tmp_path) == before  # the recorded rows are still there


def test_augment_never_replaces_a_recorded_project_but_regenerates_its_own(tmp_path, capsys):
    takes = recorded_takes(tmp_path)
    data = tmp_path / 'data'
    data.mkdir()
    synthetic.write_project(str(data), 'recorded', per_class=10)
    before = snapshot(data)
    argv = ['augment', '--input', takes, '--data-dir', str(data), '--samples', '2']
    code, err = run(argv + ['--project', 'recorded'], capsys)
    assert code == 2 and 'is the dataset of project recorded' in err, err
    assert snapshot(data) == before
    (data / 'bare.csv').write_text('class,x1\n')  # the original project's CSV, no metadata
    code, err = run(argv + ['--project', 'bare'], capsys)
    assert code == 2 and 'is the dataset of project bare' in err, err
    assert run(argv + ['--project', 'moves'], capsys)[0] == 0
    code, err = run(argv + ['--project', 'moves', '--seed', '3'], capsys)
    assert code == 0, err  # a dataset augment generated is generated again
    with open(str(data / 'moves.json')) as f:
        assert json.load(f)['generator']['seed'] == 3


def test_record_refuses_to_append_to_its_own_labels_file(tmp_path, capsys):
    labels = tmp_path / 'p.csv'
    labels.write_text('start_s,end_s,class\n0,1,GO\n')
    code, err = run(['record', '--source', str(tmp_path / 'missing.mp4'), '--project', 'p', '--labels', str(labels),
                     '--data-dir', str(tmp_path)], capsys)
    assert code == 2 and 'is an input of this run' in err, err
    assert labels.read_text() == 'start_s,end_s,class\n0,1,GO\n'


def test_check_outputs_lets_a_writer_append_to_its_own_project(tmp_path):
    synthetic.write_project(str(tmp_path), 'p', per_class=5)
    csv_path, json_path = project.project_paths(str(tmp_path), 'p')
    project.check_outputs([('project file', csv_path), ('project metadata', json_path)], str(tmp_path),
                          own=[csv_path, json_path])
    with pytest.raises(project.OutputConflictError, match='is the dataset of project p'):
        project.check_outputs([('project file', csv_path)], str(tmp_path))
