"""One validation for every way in (issue #26, part 4 for data).

Class names are checked by one function, ``sk_tracking.data.class_names.class_name_problem``,
whichever way they come in: ``record --classes`` and labels files, the logger (the
writer), ``train`` and ``dataset validate`` (the reader). Metadata is checked against its
rows by one function, ``dataset.metadata_problems``: what ``dataset validate`` rejects,
``train`` refuses. ``--max-frames`` below 1 and a logger flush period above the second
the README promises are refused too.
"""

import json
import os
import re

import pytest

import synthetic
from sk_tracking import cli
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.data import class_names, dataset, dataset_writer, logger_config, validation
from sk_tracking.data.project import DatasetError
from sk_tracking.data.recording_schedule import parse_classes
from sk_tracking.data.span_labels import LabelsError, SpanLabels
from sk_tracking.perception.layout import Layout

#: The hostile-input trial's class names, each refused everywhere.
HOSTILE = ['A,B', '"Q"', ' GO', 'GO ', 'x' * 5000, '=cmd|calc', '+1', '@SUM(A1)', 'A\x00B', 'A\nB']

POSE = Layout(('pose',))


@pytest.mark.parametrize('name', HOSTILE)
def test_the_one_check_refuses_every_hostile_class_name(name):
    assert class_names.class_name_problem(name)


@pytest.mark.parametrize('name', ['GO', 'STOP', 'thumbs up', 'swipe_left', 'Ü',
                                  'x' * class_names.MAX_CLASS_NAME_CHARS])
def test_plain_class_names_pass(name):
    assert class_names.class_name_problem(name) is None


@pytest.mark.parametrize('name', [n for n in HOSTILE if n == n.strip() and ',' not in n])
def test_record_classes_refuse_them(name):
    with pytest.raises(ParameterError, match='parameter classes: class'):
        parse_classes(['GO', name])


@pytest.mark.parametrize('name', [n for n in HOSTILE if '\n' not in n and '\x00' not in n and n == n.strip()])
def test_record_labels_files_refuse_them(tmp_path, name):
    import csv
    path = str(tmp_path / 'labels.csv')
    with open(path, 'w', newline='') as f:
        csv.writer(f).writerows([['start_s', 'end_s', 'class'], ['0', '1', 'GO'], ['1', '2', name]])
    with pytest.raises(LabelsError, match='line 3: class'):
        SpanLabels.from_csv(path)


@pytest.mark.parametrize('name', HOSTILE)
def test_the_logger_skips_them_and_says_why(tmp_path, name):
    path = str(tmp_path / 'p.csv')
    values = synthetic.rows(POSE, ('GO',), 2)[0]
    with dataset_writer.DatasetWriter(path, POSE, 'topic') as w:
        assert w.write('GO', values[0].tolist())
        assert not w.write(name, values[1].tolist())
        assert w.refused_class == class_names.class_name_problem(name)
    assert w.summary()['skipped'] == {dataset_writer.SKIP_BAD_CLASS: 1}
    assert validation.validate(path) == ([], 1)


def write_rows(folder, labels, meta_changes=None):
    """A project of ``labels`` rows (its metadata as the writer wrote it, then changed), its path."""
    path = str(folder / 'p.csv')
    values = synthetic.rows(POSE, ('GO',), len(labels))[0]
    with dataset_writer.DatasetWriter(path, POSE, 'take') as w:
        for row in values:
            w.write('GO', row.tolist())
    # Relabel in the file, as a hand edit or another tool would, and keep the metadata in step.
    with open(path) as f:
        lines = f.read().splitlines()
    import csv
    import io
    out = io.StringIO()
    writer = csv.writer(out, lineterminator='\n')
    writer.writerow(lines[0].split(','))
    for label, line in zip(labels, lines[1:]):
        writer.writerow([label] + line.split(',')[1:])
    with open(path, 'w') as f:
        f.write(out.getvalue())
    meta_path = str(folder / 'p.json')
    with open(meta_path) as f:
        meta = json.load(f)
    counts = {}
    for label in labels:
        counts[label] = counts.get(label, 0) + 1
    meta['classes'] = dict(sorted(counts.items()))
    meta['sources'][0]['classes'] = meta['classes']
    for key, value in (meta_changes or {}).items():
        meta[key] = value
    with open(meta_path, 'w') as f:
        json.dump(meta, f)
    return path


def assert_validate_and_train_refuse(path, pattern, capsys):
    problems, _ = validation.validate(path)
    assert any(re.search(pattern, p.message) for p in problems), problems
    assert cli.main(['dataset', 'validate', path]) == 1
    capsys.readouterr()
    with pytest.raises(DatasetError, match=pattern):
        dataset.read_dataset(path)
    code = cli.main(['train', '--csv', path, '--data-dir', os.path.dirname(path), '--algorithms', 'lr',
                     '--no-progress'])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert not os.path.exists(os.path.join(os.path.dirname(path), 'models'))


def test_go_and_go_space_are_not_two_classes(tmp_path, capsys):
    path = write_rows(tmp_path, ['GO', 'GO '] * 20)
    assert_validate_and_train_refuse(path, 'has a space at its start or end', capsys)


@pytest.mark.parametrize('name', ['=cmd|calc', 'x' * 5000])
def test_train_refuses_a_class_the_recorder_refuses(tmp_path, capsys, name):
    path = write_rows(tmp_path, ['GO', name] * 20)
    assert_validate_and_train_refuse(path, 'class', capsys)


@pytest.mark.parametrize('changes, pattern', [
    ({'sources': [{'name': 'a', 'first_row': 0, 'n_rows': 30}, {'name': 'b', 'first_row': 20, 'n_rows': 20}]},
     r'source .b. starts at row 20, expected 30'),
    ({'n_values': 7}, r'metadata n_values 7, but the header has 132 value columns'),
    ({'required_parts': ['face']}, r'metadata required_parts \[.face.\] must be a list of the dataset.s parts'),
    ({'kind': 'banana'}, r'metadata kind .banana. is not one of motion'),
    ({'classes': {'GO': 39}}, r'metadata classes .* differ from the rows'),
])
def test_metadata_that_lies_is_rejected_by_validate_and_train_alike(tmp_path, capsys, changes, pattern):
    path = write_rows(tmp_path, ['GO', 'STOP'] * 20, changes)
    assert_validate_and_train_refuse(path, pattern, capsys)


def test_a_source_claiming_other_classes_than_its_rows_is_rejected(tmp_path, capsys):
    path = write_rows(tmp_path, ['GO', 'STOP'] * 20)
    with open(str(tmp_path / 'p.json')) as f:
        meta = json.load(f)
    meta['sources'][0]['classes'] = {'GO': 40}
    with open(str(tmp_path / 'p.json'), 'w') as f:
        json.dump(meta, f)
    assert_validate_and_train_refuse(path, r'source .take. claims classes', capsys)


def test_an_honest_dataset_still_validates_and_trains(tmp_path, capsys):
    path = synthetic.write_project(str(tmp_path), 'p', per_class=20, n_sources=2)
    assert validation.validate(path)[0] == []
    assert cli.main(['train', '--csv', path, '--data-dir', str(tmp_path), '--algorithms', 'lr',
                     '--no-progress']) == 0


@pytest.mark.parametrize('argv', [
    ['record', '--source', 'x.mp4', '--project', 'p', '--classes', 'A'],
    ['landmarks', 'x.mp4'], ['gestures', 'x.mp4'], ['predict', '--model', 'm', 'x.mp4']])
@pytest.mark.parametrize('value', ['-1', '0'])
def test_max_frames_below_one_is_refused_in_one_line(tmp_path, capsys, argv, value):
    code = cli.main(argv + ['--max-frames', value] + (['--data-dir', str(tmp_path)] if argv[0] == 'record' else []))
    err = capsys.readouterr().err
    assert code == 2 and err.strip() == 'sk_tracking %s: --max-frames must be >= 1 (frames or messages to read), ' \
                                        'got %s' % (argv[0], value), err
    assert os.listdir(str(tmp_path)) == []


@pytest.mark.parametrize('value', [1e9, 1.5, 'inf', float('inf')])
def test_the_logger_refuses_a_flush_period_longer_than_the_promised_second(tmp_path, value):
    params = {'data_dir': str(tmp_path), 'flush_period_s': value}
    with pytest.raises(ParameterError, match='parameter flush_period_s must be'):
        logger_config.logger_config(lambda name: params.get(name, MISSING))


def test_the_logger_takes_a_flush_period_up_to_a_second(tmp_path):
    params = {'data_dir': str(tmp_path), 'flush_period_s': logger_config.MAX_FLUSH_PERIOD_S}
    assert logger_config.logger_config(lambda name: params.get(name, MISSING)).flush_period_s == 1.0
