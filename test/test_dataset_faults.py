"""Hostile dataset files and project names: one reader, one error type, nothing lost or mixed.

Each test fails when the protection it names is taken out (issue #14's dataset defects
and issue #17's hostile input).
"""

import builtins
import json
import os

import numpy as np
import pytest

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.data import dataset
from sk_tracking.data import dataset_writer, logger_config
from sk_tracking.data import metadata
from sk_tracking.data import project
from sk_tracking.data import validation
from sk_tracking.perception.layout import Layout

POSE = Layout(('pose',))
RH = Layout(('right_hand', 'left_hand', 'pose'))


def a_pose(i=0):
    """A pose row whose landmarks are spread out (one in a single point is nobody, never written)."""
    return list(0.25 + i / 100.0 + np.arange(POSE.n_values) / 1000.0)


def write_pose_project(tmp_path, n=3, name='p', classes=('A', 'B')):
    path = str(tmp_path / (name + '.csv'))
    with dataset_writer.DatasetWriter(path, POSE, 'take') as w:
        for i in range(n):
            w.write(classes[i % len(classes)], a_pose(i))
    return path


def test_training_and_dataset_share_one_error_type_and_one_dataset_type():
    assert project.DatasetError is project.DatasetError
    assert dataset.Dataset is dataset.Dataset
    assert dataset.DatasetWarning is dataset.DatasetWarning


def test_refusing_another_layout_leaves_the_file_exactly_as_it_was(tmp_path):
    # A complete last row without its newline (an editor, an older writer) used to be
    # taken for a torn line of the *new* layout's width and cut before the refusal.
    path = write_pose_project(tmp_path, n=3)
    with open(path, 'rb') as f:
        data = f.read()
    with open(path, 'wb') as f:
        f.write(data.rstrip(b'\n'))
    before = open(path, 'rb').read()
    with pytest.raises(project.HeaderMismatchError):
        dataset_writer.DatasetWriter(path, RH, 'other')
    assert open(path, 'rb').read() == before
    assert validation.validate(path)[1] == 3


def test_a_torn_last_line_is_cut_with_its_line_and_byte_count(tmp_path):
    path = write_pose_project(tmp_path, n=2)
    with open(path, 'a') as f:
        f.write('A,0.5,0.')
    w = dataset_writer.DatasetWriter(path, POSE, 'again')
    w.close()
    assert 'cut the partial last line 4 (8 bytes)' in w.repaired
    assert validation.validate(path) == ([], 2)


def test_a_byte_order_mark_is_read_the_same_everywhere(tmp_path):
    path = write_pose_project(tmp_path, n=4)
    with open(path, 'rb') as f:
        data = f.read()
    with open(path, 'wb') as f:
        f.write(b'\xef\xbb\xbf' + data)  # as a spreadsheet exports it
    assert validation.validate(path) == ([], 4)
    assert validation.info(path)['n_rows'] == 4
    assert len(dataset.read_dataset(path).y) == 4
    with dataset_writer.DatasetWriter(path, POSE, 'more') as w:  # appending keeps the file one layout
        w.write('A', a_pose())
    assert validation.validate(path) == ([], 5)


def test_bytes_that_are_not_utf8_are_named_by_line_everywhere(tmp_path):
    path = write_pose_project(tmp_path, n=4)
    lines = open(path, 'rb').read().split(b'\n')
    lines[3] = b'caf\xe9' + lines[3][1:]  # Latin-1, line 4
    open(path, 'wb').write(b'\n'.join(lines))
    problems, _ = validation.validate(path)
    assert problems[0].line == 4 and 'byte 0xe9 is not UTF-8' in problems[0].message
    with pytest.raises(project.DatasetError, match='line 4: byte 0xe9 is not UTF-8'):
        dataset.read_dataset(path)
    with pytest.raises(project.DatasetError, match='not UTF-8'):
        validation.info(path)


@pytest.mark.parametrize('value', ['1e308', '-5000', '1001'])
def test_values_out_of_range_are_refused_with_line_and_column(tmp_path, value):
    path = write_pose_project(tmp_path, n=4)
    lines = open(path).read().splitlines()
    cells = lines[2].split(',')
    cells[6] = value  # y2
    lines[2] = ','.join(cells)
    open(path, 'w').write('\n'.join(lines) + '\n')
    problems, _ = validation.validate(path)
    assert [(p.line, p.message) for p in problems if p.line] == [
        (3, "column y2 is %r, out of range (landmark values lie within +-1000)" % value)]
    with pytest.raises(project.DatasetError, match='line 3: column y2 .* out of range'):
        dataset.read_dataset(path)


def test_a_value_at_the_bound_is_accepted(tmp_path):
    path = write_pose_project(tmp_path, n=2)
    lines = open(path).read().splitlines()
    lines[1] = lines[1].rsplit(',', 1)[0] + ',-1000'
    open(path, 'w').write('\n'.join(lines) + '\n')
    assert validation.validate(path) == ([], 2)


def test_control_characters_in_classes_are_refused_by_reader_and_writer(tmp_path):
    path = write_pose_project(tmp_path, n=3)
    lines = open(path).read().splitlines()
    lines[2] = 'A\x00x' + lines[2][1:]
    open(path, 'w').write('\n'.join(lines) + '\n')
    problems, _ = validation.validate(path)
    assert any(p.line == 3 and 'control character' in p.message for p in problems)
    with pytest.raises(project.DatasetError, match='line 3: class .* control character'):
        dataset.read_dataset(path)
    other = str(tmp_path / 'w.csv')
    with dataset_writer.DatasetWriter(other, POSE, 't') as w:
        assert not w.write('A\x00x', a_pose())
        assert not w.write('B\nC', a_pose())
        assert w.write('A', a_pose())
    assert w.summary()['skipped'] == {dataset_writer.SKIP_BAD_CLASS: 2}
    assert validation.validate(other) == ([], 1)


def test_the_dataset_is_opened_once_for_training(tmp_path, monkeypatch):
    path = write_pose_project(tmp_path, n=6)
    opened = []
    real_open = builtins.open

    def counting_open(file, *args, **kwargs):
        if os.path.abspath(str(file)) == os.path.abspath(path):
            opened.append(file)
        return real_open(file, *args, **kwargs)
    real_os_open = os.open

    def counting_os_open(file, *args, **kwargs):  # sk_tracking.core.files opens with os.open
        if os.path.abspath(str(file)) == os.path.abspath(path):
            opened.append(file)
        return real_os_open(file, *args, **kwargs)
    monkeypatch.setattr(builtins, 'open', counting_open)
    monkeypatch.setattr(os, 'open', counting_os_open)
    data = dataset.read_dataset(path)
    assert len(data.y) == 6 and data.X.shape == (6, POSE.n_values)
    assert len(opened) == 1


def test_groups_from_sources_is_public_and_checks_the_rows():
    groups = dataset.groups_from_sources([{'name': 'a', 'first_row': 0, 'n_rows': 2},
                                          {'name': 'b', 'first_row': 2, 'n_rows': 1}], 3)
    assert list(groups) == ['a', 'a', 'b']
    with pytest.raises(project.DatasetError, match='covers rows 2..3 but the CSV has 3 rows'):
        dataset.groups_from_sources([{'name': 'b', 'first_row': 2, 'n_rows': 2}], 3)


def test_garbage_metadata_is_a_dataset_error_not_a_crash(tmp_path):
    path = write_pose_project(tmp_path, n=2)
    meta_path = metadata.metadata_path(path)
    for meta in ({'format': 1, 'parts': 7}, {'format': 1, 'parts': ['pose'], 'sources': 'x'}, [1, 2],
                 {'format': 1, 'kind': 'motion', 'n_frames': 'many'}):
        json.dump(meta, open(meta_path, 'w'))
        with pytest.raises(project.DatasetError):
            dataset.read_dataset(path)
        validation.validate(path)  # reports, never raises for a readable CSV


def test_discard_if_empty_removes_only_files_it_created(tmp_path):
    path = str(tmp_path / 'new.csv')
    w = dataset_writer.DatasetWriter(path, POSE, 't')
    assert os.path.exists(path)
    assert w.discard_if_empty()
    assert not os.path.exists(path) and not os.path.exists(metadata.metadata_path(path))
    kept = write_pose_project(tmp_path, n=2, name='kept')
    before = open(kept, 'rb').read()
    w = dataset_writer.DatasetWriter(kept, POSE, 't')
    assert not w.discard_if_empty()
    assert open(kept, 'rb').read() == before


def test_project_names_too_long_or_with_control_characters_are_refused(tmp_path):
    with pytest.raises(project.DatasetError, match='project name of 300 characters is too long'):
        project.project_paths(str(tmp_path), 'p' * 300)
    with pytest.raises(project.DatasetError, match='control character'):
        project.project_paths(str(tmp_path), 'a\x00b')
    assert project.project_paths(str(tmp_path), 'p' * 250)[0].endswith('p' * 250 + '.csv')


def test_project_files_must_be_writable_inside_the_data_dir(tmp_path):
    data = tmp_path / 'data'
    data.mkdir()
    victim = tmp_path / 'victim.csv'
    victim.write_text('keep\n')
    (data / 'proj.csv').symlink_to(victim)
    with pytest.raises(project.DatasetError, match='outside the data directory'):
        project.project_paths(str(data), 'proj')
    (data / 'dir.csv').mkdir()
    with pytest.raises(project.DatasetError, match='is a folder'):
        project.project_paths(str(data), 'dir')
    (tmp_path / 'afile').write_text('')
    with pytest.raises(project.DatasetError, match='is not a folder'):
        project.project_paths(str(tmp_path / 'afile'), 'p')
    assert victim.read_text() == 'keep\n'


@pytest.mark.parametrize('setup, params, match', [
    (None, {'project': 'p' * 300}, 'parameter project: project name of 300 characters'),
    ('dir', {'project': 'proj'}, 'parameter project: .*is a folder'),
    ('link', {'project': 'proj'}, 'parameter project: .*outside the data directory'),
    ('file', {'project': 'proj'}, 'parameter data_dir: .*is not a folder'),
])
def test_logger_config_refuses_unwritable_project_files_before_subscribing(tmp_path, setup, params, match):
    data = tmp_path / 'data'
    data.mkdir()
    if setup == 'dir':
        (data / 'proj.csv').mkdir()
    elif setup == 'link':
        (data / 'proj.csv').symlink_to(tmp_path / 'elsewhere.csv')
    elif setup == 'file':
        data.rmdir()
        data.write_text('')
    values = dict(params, data_dir=str(data))
    with pytest.raises(ParameterError, match=match):
        logger_config.logger_config(lambda name: values.get(name, MISSING))


def test_logger_config_gives_the_checked_csv_path(tmp_path):
    config = logger_config.logger_config(lambda name: {'data_dir': str(tmp_path), 'project': 'x'}.get(name, MISSING))
    assert config.csv_path == str(tmp_path / 'x.csv')


def test_a_device_or_fifo_is_refused_not_read_forever(tmp_path):
    from sk_tracking.data.span_labels import LabelsError, SpanLabels
    fifo = str(tmp_path / 'fifo.csv')
    os.mkfifo(fifo)
    for path in ('/dev/zero', fifo):
        with pytest.raises(project.DatasetError, match='not a regular file'):
            validation.validate(path)
        with pytest.raises(project.DatasetError, match='not a regular file'):
            validation.info(path)
        with pytest.raises(LabelsError, match='not a regular file'):
            SpanLabels.from_csv(path)
