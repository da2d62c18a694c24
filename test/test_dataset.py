"""The dataset CSV writer, its metadata, and the info/validate readers (no ROS)."""

import csv
import json
import os

import numpy as np
import pytest

from sk_tracking.data import dataset_writer, logger_config
from sk_tracking.data import project
from sk_tracking.data import validation
from sk_tracking.perception.layout import PART_SIZES, Layout, LayoutError, candidate_layouts

RH = ('right_hand', 'left_hand', 'pose')


class FakeClock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def frame_values(layout, seed):
    return np.random.default_rng(seed).random(layout.n_values).tolist()


def read_rows(path):
    with open(path, newline='') as f:
        return list(csv.reader(f))


@pytest.mark.parametrize('parts', [c.parts for c in candidate_layouts()], ids=lambda p: '+'.join(p))
def test_header_is_exact_for_every_combination_of_parts(tmp_path, parts):
    layout = Layout(parts)
    n = sum(PART_SIZES[p] for p in parts)
    expected = 'class,' + ','.join('x%d,y%d,z%d,v%d' % (i, i, i, i) for i in range(1, n + 1))
    with dataset_writer.DatasetWriter(str(tmp_path / 'p.csv'), layout, 'test'):
        pass
    with open(tmp_path / 'p.csv') as f:
        assert f.read() == expected + '\n'


def test_rows_round_trip_exactly_with_their_class(tmp_path):
    layout = Layout(RH)
    frames = [frame_values(layout, i) for i in range(5)]
    path = str(tmp_path / 'p.csv')
    with dataset_writer.DatasetWriter(path, layout, 'test') as w:
        for i, values in enumerate(frames):
            assert w.write('GO' if i < 3 else 'STOP', values, [True] * 3)
    rows = read_rows(path)
    assert len(rows) == 6
    assert [r[0] for r in rows[1:]] == ['GO', 'GO', 'GO', 'STOP', 'STOP']
    for row, values in zip(rows[1:], frames):
        assert [float(v) for v in row[1:]] == values  # repr round-trips float64 exactly


def test_metadata_has_the_documented_keys_and_counts(tmp_path):
    layout = Layout(RH)
    path = str(tmp_path / 'demo.csv')
    with dataset_writer.DatasetWriter(path, layout, 'video.mp4') as w:
        for i in range(7):
            w.write('GO' if i % 2 else 'STOP', frame_values(layout, i), [True] * 3)
    with open(tmp_path / 'demo.json') as f:
        meta = json.load(f)
    assert set(meta) == {'format', 'project', 'parts', 'n_values', 'classes', 'sources',
                         'mediapipe_version', 'created', 'updated'}
    assert meta['format'] == 1 and meta['project'] == 'demo'
    assert meta['parts'] == list(RH) and meta['n_values'] == 300
    assert meta['classes'] == {'GO': 3, 'STOP': 4}
    assert meta['sources'] == [{'name': 'video.mp4', 'first_row': 0, 'n_rows': 7,
                                'classes': {'GO': 3, 'STOP': 4}}]
    assert meta['created'].endswith('Z') and meta['updated'].endswith('Z')


def test_second_source_appends_with_its_first_row(tmp_path):
    layout = Layout(['pose'])
    path = str(tmp_path / 'demo.csv')
    with dataset_writer.DatasetWriter(path, layout, 'a.mp4') as w:
        for i in range(4):
            w.write('UP', frame_values(layout, i))
    with dataset_writer.DatasetWriter(path, layout, 'b.mp4') as w:
        assert w.first_row == 4
        for i in range(3):
            w.write('DOWN', frame_values(layout, i))
    meta = json.load(open(tmp_path / 'demo.json'))
    assert meta['classes'] == {'DOWN': 3, 'UP': 4}
    assert [(s['name'], s['first_row'], s['n_rows']) for s in meta['sources']] == [
        ('a.mp4', 0, 4), ('b.mp4', 4, 3)]
    rows = read_rows(path)
    assert len(rows) == 8 and rows.count(rows[0]) == 1  # one header only


def test_header_mismatch_refuses_naming_both_layouts_and_leaves_file_untouched(tmp_path):
    path = str(tmp_path / 'demo.csv')
    with dataset_writer.DatasetWriter(path, Layout(['right_hand', 'pose']), 'a') as w:
        w.write('GO', frame_values(Layout(['right_hand', 'pose']), 0))
    before_csv = open(path, 'rb').read()
    before_json = open(tmp_path / 'demo.json', 'rb').read()
    mtime = os.stat(path).st_mtime_ns
    with pytest.raises(project.HeaderMismatchError) as err:
        dataset_writer.DatasetWriter(path, Layout(RH), 'b')
    text = str(err.value)
    assert 'right_hand,pose (54 landmarks, 216 values)' in text
    assert 'right_hand,left_hand,pose (75 landmarks, 300 values)' in text
    assert open(path, 'rb').read() == before_csv
    assert open(tmp_path / 'demo.json', 'rb').read() == before_json
    assert os.stat(path).st_mtime_ns == mtime


def test_header_mismatch_with_a_foreign_csv_is_refused_untouched(tmp_path):
    path = tmp_path / 'demo.csv'
    path.write_text('name,a,b\nx,1,2\n')
    with pytest.raises(project.HeaderMismatchError, match='header of 3 columns starting name,a,b'):
        dataset_writer.DatasetWriter(str(path), Layout(['pose']), 'b')
    assert path.read_text() == 'name,a,b\nx,1,2\n'
    assert not (tmp_path / 'demo.json').exists()


def test_frames_missing_a_required_part_are_skipped_and_counted(tmp_path):
    layout = Layout(RH)
    path = str(tmp_path / 'p.csv')
    with dataset_writer.DatasetWriter(path, layout, 't', required_parts=('right_hand', 'pose')) as w:
        assert w.write('GO', frame_values(layout, 0), [True, False, True])
        assert not w.write('GO', frame_values(layout, 1), [False, True, True])
        assert not w.write('GO', frame_values(layout, 2), [False, False, True])
        assert not w.write('GO', frame_values(layout, 3), [True, True, False])
        assert not w.write('', frame_values(layout, 4), [True, True, True])
        assert not w.write('GO', frame_values(Layout(['pose']), 4), [True], layout=Layout(['pose']))
    assert w.skipped == {'missing right_hand': 2, 'missing pose': 1, 'unlabelled': 1, 'other layout': 1}
    assert len(read_rows(path)) == 2
    assert w.summary()['rows_written'] == 1


def test_required_part_outside_layout_is_refused(tmp_path):
    with pytest.raises(LayoutError, match='face'):
        dataset_writer.DatasetWriter(str(tmp_path / 'p.csv'), Layout(RH), 't', required_parts=('face',))


def test_wrong_width_row_is_refused_not_written(tmp_path):
    path = str(tmp_path / 'p.csv')
    with dataset_writer.DatasetWriter(path, Layout(['pose']), 't') as w:
        with pytest.raises(LayoutError, match='131 values'):
            w.write('GO', [0.0] * 131)
    assert len(read_rows(path)) == 1


def test_rows_reach_the_file_once_the_flush_period_passes(tmp_path):
    clock = FakeClock()
    layout = Layout(['pose'])
    path = str(tmp_path / 'p.csv')
    w = dataset_writer.DatasetWriter(path, layout, 't', flush_period_s=1.0, clock=clock)
    w.write('GO', frame_values(layout, 0))
    clock.t = 0.5
    w.write('GO', frame_values(layout, 1))
    assert len(read_rows(path)) == 1  # still buffered: proves rows are not written one by one
    clock.t = 1.0
    w.write('GO', frame_values(layout, 2))
    assert len(read_rows(path)) == 4
    assert json.load(open(tmp_path / 'p.json'))['classes'] == {'GO': 3}
    w.write('GO', frame_values(layout, 3))
    clock.t = 2.1
    w.flush_if_due()  # a timer's flush when no message arrives
    assert len(read_rows(path)) == 5
    w.write('STOP', frame_values(layout, 4))
    w.close()
    assert len(read_rows(path)) == 6
    assert json.load(open(tmp_path / 'p.json'))['classes'] == {'GO': 4, 'STOP': 1}
    with pytest.raises(project.DatasetError, match='after close'):
        w.write('GO', frame_values(layout, 5))


def test_csv_without_metadata_is_adopted_with_its_rows_counted(tmp_path):
    layout = Layout(['pose'])
    path = tmp_path / 'old.csv'
    lines = [','.join(layout.csv_header())] + ['A,' + ','.join(['0.5'] * 132)] * 2
    path.write_text('\n'.join(lines))  # no final newline, as a crash can leave it
    with dataset_writer.DatasetWriter(str(path), layout, 'new') as w:
        w.write('B', frame_values(layout, 0))
    meta = json.load(open(tmp_path / 'old.json'))
    assert meta['classes'] == {'A': 2, 'B': 1}
    assert [(s['first_row'], s['n_rows']) for s in meta['sources']] == [(0, 2), (2, 1)]
    problems, n_rows = validation.validate(str(path))
    assert problems == [] and n_rows == 3


def test_metadata_claiming_more_rows_than_the_csv_is_refused(tmp_path):
    layout = Layout(['pose'])
    path = str(tmp_path / 'p.csv')
    with dataset_writer.DatasetWriter(path, layout, 't') as w:
        w.write('A', frame_values(layout, 0))
        w.write('A', frame_values(layout, 1))
    lines = open(path).read().splitlines()
    open(path, 'w').write('\n'.join(lines[:2]) + '\n')
    with pytest.raises(project.DatasetError, match='1 rows but its metadata accounts for 2'):
        dataset_writer.DatasetWriter(path, layout, 't')


def test_project_names_must_be_plain_file_names(tmp_path):
    assert project.project_paths(str(tmp_path), 'demo') == (str(tmp_path / 'demo.csv'), str(tmp_path / 'demo.json'))
    for bad in ('', '../x', 'a/b', '.hidden'):
        with pytest.raises(project.DatasetError):
            project.project_paths(str(tmp_path), bad)


def test_data_dir_is_expanded_at_run_time(monkeypatch, tmp_path):
    monkeypatch.setenv('HOME', str(tmp_path))
    assert project.expand_data_dir(project.DEFAULT_DATA_DIR) == str(tmp_path / '.ros' / 'sk_tracking')


def write_valid(tmp_path, n=4):
    layout = Layout(['right_hand'])
    path = str(tmp_path / 'v.csv')
    with dataset_writer.DatasetWriter(path, layout, 't') as w:
        for i in range(n):
            w.write('GO' if i % 2 else 'STOP', frame_values(layout, i))
    return path


def test_validate_accepts_a_written_file(tmp_path):
    path = write_valid(tmp_path)
    assert validation.validate(path) == ([], 4)


def test_validate_reports_truncated_row_and_non_numeric_value_by_line(tmp_path):
    path = write_valid(tmp_path)
    lines = open(path).read().splitlines()
    lines[2] = ','.join(lines[2].split(',')[:40])          # line 3: truncated
    cells = lines[4].split(',')
    cells[7] = 'abc'                                       # line 5: column z2
    lines[4] = ','.join(cells)
    open(path, 'w').write('\n'.join(lines) + '\n')
    problems, n_rows = validation.validate(path)
    by_line = {p.line: p.message for p in problems}
    assert sorted(by_line) == [3, 5]
    assert 'row has 39 values, the header has 84 (truncated)' in by_line[3]
    assert "column z2 is 'abc'" in by_line[5]
    assert n_rows == 4


def test_validate_reports_nan_and_metadata_disagreement(tmp_path):
    path = write_valid(tmp_path)
    with open(path, 'a') as f:
        f.write('GO,' + ','.join(['nan'] + ['0.1'] * 83) + '\n')
    problems, _ = validation.validate(path)
    assert Problem_lines(problems) == [0, 0, 6]
    assert "column x1 is 'nan'" in [p.message for p in problems if p.line == 6][0]
    assert any('metadata classes' in p.message for p in problems)


def Problem_lines(problems):
    return sorted(p.line for p in problems)


def test_validate_reports_a_bad_header(tmp_path):
    path = tmp_path / 'h.csv'
    path.write_text('class,x1,y1,z1,w1\n')
    problems, _ = validation.validate(str(path))
    assert problems[0].line == 1


def test_info_counts_classes_and_names_the_layout(tmp_path):
    path = write_valid(tmp_path, n=5)
    summary = validation.info(path)
    assert summary['parts'] == ['right_hand'] and summary['n_values'] == 84
    assert summary['n_rows'] == 5 and summary['classes'] == {'GO': 2, 'STOP': 3}
    assert summary['sources'][0]['n_rows'] == 5


def test_info_refuses_a_file_that_is_not_a_dataset(tmp_path):
    path = tmp_path / 'x.csv'
    path.write_text('a,b\n')
    with pytest.raises(project.DatasetError, match='not a dataset CSV'):
        validation.info(str(path))


def test_logger_config_defaults_and_expands_data_dir(monkeypatch, tmp_path):
    from sk_tracking.core.params import MISSING
    monkeypatch.setenv('HOME', str(tmp_path))
    config = logger_config.logger_config(lambda name: MISSING)
    assert config.data_dir == str(tmp_path / '.ros' / 'sk_tracking')
    assert (config.project, config.required_parts, config.flush_period_s) == ('demo', (), 1.0)
    params = {'data_dir': '~/x', 'project': 'p', 'required_parts': 'pose,right_hand', 'flush_period_s': 0.2}
    config = logger_config.logger_config(lambda name: params.get(name, MISSING))
    assert config.data_dir == str(tmp_path / 'x') and config.required_parts == ('pose', 'right_hand')


def test_logger_config_names_the_first_bad_parameter_in_the_order_the_node_always_had(tmp_path):
    # logger_bad_param.test runs one listener after another and the values stay on the
    # parameter server: each run's new bad value must be the one named.
    from sk_tracking.core.params import MISSING, ParameterError
    values = {'data_dir': str(tmp_path), 'flush_period_s': 1e9, 'required_parts': 'tail'}
    with pytest.raises(ParameterError, match="^parameter required_parts: unknown part 'tail'"):
        logger_config.logger_config(lambda name: values.get(name, MISSING))
    values['project'] = 'a/b'
    with pytest.raises(ParameterError, match='^parameter project: project name .a/b. must be a plain file name'):
        logger_config.logger_config(lambda name: values.get(name, MISSING))


def test_logger_config_says_whose_exit_ends_the_launch(tmp_path):
    # record.launch: the publisher's exit ends the launch once every row is written.
    from sk_tracking.core.params import MISSING, ParameterError
    params = {'data_dir': str(tmp_path), 'end_launch_after': ' /mediapipe '}
    assert logger_config.logger_config(lambda name: params.get(name, MISSING)).end_launch_after == '/mediapipe'
    assert logger_config.logger_config(lambda name: MISSING if name != 'data_dir' else str(tmp_path)) \
        .end_launch_after == ''
    with pytest.raises(ParameterError, match='parameter end_launch_after must be a string'):
        logger_config.logger_config(lambda name: {'data_dir': str(tmp_path), 'end_launch_after': 3}.get(name, MISSING))


@pytest.mark.parametrize('name, value', [
    ('data_dir', ''), ('project', 'a/b'), ('required_parts', 'tail'), ('flush_period_s', 0),
    ('flush_period_s', 'often')])
def test_logger_config_names_the_bad_parameter(name, value):
    from sk_tracking.core.params import MISSING, ParameterError
    with pytest.raises(ParameterError, match='parameter %s' % name):
        logger_config.logger_config(lambda n: value if n == name else MISSING)
