"""``dataset info`` and ``dataset validate`` from the command line."""

import json

from sk_tracking import cli
from sk_tracking.data import dataset_writer
from sk_tracking.perception.layout import Layout


def make_project(tmp_path, n=6):
    layout = Layout(['left_hand'])
    path = str(tmp_path / 'p.csv')
    with dataset_writer.DatasetWriter(path, layout, 'cam') as w:
        for i in range(n):
            w.write(('OPEN', 'FIST')[i % 2], [i + k / 100.0 for k in range(layout.n_values)])
    return path


def test_info_prints_per_class_counts(tmp_path, capsys):
    path = make_project(tmp_path)
    assert cli.main(['dataset', 'info', path]) == 0
    out = capsys.readouterr().out
    assert '6 rows, left_hand' in out and 'FIST' in out and 'source cam: rows 0-5' in out
    assert cli.main(['dataset', 'info', path, '--json']) == 0
    assert json.loads(capsys.readouterr().out)['classes'] == {'FIST': 3, 'OPEN': 3}


def test_validate_exits_zero_on_a_good_file(tmp_path, capsys):
    assert cli.main(['dataset', 'validate', make_project(tmp_path)]) == 0
    assert '6 rows, valid' in capsys.readouterr().out


def test_validate_reports_line_numbers_and_exits_non_zero(tmp_path, capsys):
    path = make_project(tmp_path)
    lines = open(path).read().splitlines()
    lines[3] = lines[3].rsplit(',', 5)[0]                  # line 4 truncated
    cells = lines[6].split(',')
    cells[10] = 'oops'                                     # line 7: value of column y3
    lines[6] = ','.join(cells)
    open(path, 'w').write('\n'.join(lines) + '\n')
    assert cli.main(['dataset', 'validate', path]) == 1
    out = capsys.readouterr().out
    assert '%s:4: row has 79 values, the header has 84 (truncated)' % path in out
    assert "%s:7: column y3 is 'oops', not a finite number" % path in out
    assert cli.main(['dataset', 'validate', path, '--json']) == 1
    report = json.loads(capsys.readouterr().out)
    assert not report['valid'] and [p['line'] for p in report['problems']] == [4, 7]


def test_missing_file_is_a_user_error(tmp_path, capsys):
    assert cli.main(['dataset', 'info', str(tmp_path / 'none.csv')]) == 2
    assert 'No such file' in capsys.readouterr().err
