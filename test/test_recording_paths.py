"""Where ``record`` and the CSV logger write: inside the data directory, or outside on request.

A project file that resolves outside ``--data-dir`` (``<data_dir>/p.csv`` a symlink to
another folder) is refused in one line naming the path and ``--allow-outside``; with
``--allow-outside`` (``allow_outside_data_dir`` for the logger) the rows go through the
link and the metadata stays at ``<data_dir>/p.json``, where readers of ``p.csv`` look.
Real MediaPipe on the registry's Sports2D demo video; a bag of Holistic messages for
the bag path.
"""

import csv
import json
import os

import numpy as np
import pytest
from media import registry

from sk_tracking import cli
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.data import dataset
from sk_tracking.data import dataset_writer, logger_config
from sk_tracking.data import project as projects
from sk_tracking.data import validation
from sk_tracking.perception.layout import Layout

DEMO = 'sports2d_demo.mp4'
LAYOUT = Layout(['right_hand', 'pose'])


def record(*argv):
    return cli.main(['record'] + list(argv))


def write_labels(path, rows):
    with open(path, 'w') as f:
        f.write('start_s,end_s,class\n')
        for row in rows:
            f.write('%s,%s,%s\n' % row)
    return str(path)


def read_rows(path):
    with open(path, newline='') as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.fixture
def linked(tmp_path):
    """(data dir, target folder): ``data/p.csv`` is a dangling symlink to ``elsewhere/take.csv``."""
    data, elsewhere = tmp_path / 'data', tmp_path / 'elsewhere'
    data.mkdir()
    elsewhere.mkdir()
    (data / 'p.csv').symlink_to(elsewhere / 'take.csv')
    return data, elsewhere


# --- library: project_paths, DatasetWriter, logger_config -----------------------------

def test_project_paths_pass_allow_outside_to_the_path_check(linked):
    data, elsewhere = linked
    with pytest.raises(projects.DatasetError, match='outside the data directory.*--allow-outside'):
        projects.project_paths(str(data), 'p')
    assert projects.project_paths(str(data), 'p', allow_outside=True) == (
        str(elsewhere / 'take.csv'), str(data / 'p.json'))


def test_the_writer_keeps_metadata_where_it_is_told_not_beside_the_link_target(linked):
    data, elsewhere = linked
    csv_path, json_path = projects.project_paths(str(data), 'p', allow_outside=True)
    with dataset_writer.DatasetWriter(csv_path, LAYOUT, 't', json_path=json_path) as w:
        w.write('GO', list(0.25 + np.arange(LAYOUT.n_values) / 1000.0))
    assert sorted(os.listdir(elsewhere)) == ['take.csv']
    loaded = dataset.read_dataset(str(data / 'p.csv'))  # through the link, metadata beside it
    assert loaded.metadata['classes'] == {'GO': 1}
    assert list(loaded.y) == ['GO']


def logger_values(data, **extra):
    values = dict(dict(data_dir=str(data), project='p'), **extra)
    return lambda name: values.get(name, MISSING)


def test_logger_config_refuses_a_link_out_naming_the_parameter_to_allow_it(linked):
    data, _ = linked
    with pytest.raises(ParameterError, match='parameter project: .*outside the data directory.*'
                                             'allow_outside_data_dir'):
        logger_config.logger_config(logger_values(data))
    with pytest.raises(ParameterError, match='outside the data directory'):
        logger_config.logger_config(logger_values(data, allow_outside_data_dir=False))
    config = logger_config.logger_config(logger_values(data, project='q'))  # no link: the default is off
    assert config.allow_outside_data_dir is False and config.json_path == str(data / 'q.json')


def test_logger_config_allow_outside_data_dir_passes_through(linked):
    data, elsewhere = linked
    for on in (True, 'enable'):
        config = logger_config.logger_config(logger_values(data, allow_outside_data_dir=on))
        assert config.allow_outside_data_dir is True
        assert (config.csv_path, config.json_path) == (str(elsewhere / 'take.csv'), str(data / 'p.json'))


def test_logger_config_bad_allow_outside_data_dir_names_itself(linked):
    data, _ = linked
    with pytest.raises(ParameterError, match='allow_outside_data_dir'):
        logger_config.logger_config(logger_values(data, allow_outside_data_dir='maybe'))


# --- record on a real video -----------------------------------------------------------

def test_record_refuses_a_project_file_outside_naming_the_path_and_the_flag(tmp_path, linked, capsys):
    data, elsewhere = linked
    labels = write_labels(tmp_path / 'l.csv', [(0.3, 0.4, 'A')])
    assert record('--source', registry(DEMO), '--labels', labels, '--project', 'p', '--data-dir', str(data),
                  '--solution', 'pose') == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert str(data / 'p.csv') in err and str(elsewhere / 'take.csv') in err
    assert '--allow-outside' in err
    assert os.listdir(elsewhere) == [] and sorted(os.listdir(data)) == ['p.csv']


def test_record_allow_outside_writes_through_the_link(tmp_path, linked, capsys):
    data, elsewhere = linked
    labels = write_labels(tmp_path / 'l.csv', [(0.3, 0.5, 'A')])
    assert record('--source', registry(DEMO), '--labels', labels, '--project', 'p', '--data-dir', str(data),
                  '--solution', 'pose', '--allow-outside', '--json') == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary['rows_written'] > 0
    header, rows = read_rows(elsewhere / 'take.csv')
    assert header == Layout(['pose']).csv_header() and len(rows) == summary['rows_written']
    assert sorted(os.listdir(elsewhere)) == ['take.csv']  # no temp file, no metadata beside the target
    with open(data / 'p.json') as f:
        assert json.load(f)['classes'] == {'A': len(rows)}
    assert validation.validate(str(data / 'p.csv'))[0] == []


# --- record on a bag ------------------------------------------------------------------

def write_bag(path, n_messages):
    rosbag = pytest.importorskip('rosbag')
    import rospy
    from sk_tracking.msg import Holistic
    with rosbag.Bag(str(path), 'w') as bag:
        for i in range(n_messages):
            msg = Holistic()
            msg.header.stamp = rospy.Time.from_sec(100.0 + i / 30.0)
            msg.parts = list(LAYOUT.parts)
            msg.present = [True] * len(LAYOUT.parts)
            msg.H_Key = [0.25 + (i + k) % 7 / 64.0 for k in range(LAYOUT.n_values)]
            msg.Name = 'GO' if i % 2 else 'STOP'
            bag.write('/H_Topic', msg, msg.header.stamp)
    return str(path)


def test_record_from_a_bag_allow_outside_writes_through_the_link(tmp_path, linked, capsys):
    data, elsewhere = linked
    bag = write_bag(tmp_path / 's.bag', 10)
    assert record('--source', bag, '--project', 'p', '--data-dir', str(data)) == 2
    assert '--allow-outside' in capsys.readouterr().err
    assert os.listdir(elsewhere) == []
    assert record('--source', bag, '--project', 'p', '--data-dir', str(data), '--allow-outside', '--json') == 0
    assert json.loads(capsys.readouterr().out)['classes'] == {'GO': 5, 'STOP': 5}
    assert len(read_rows(elsewhere / 'take.csv')[1]) == 10
    assert sorted(os.listdir(elsewhere)) == ['take.csv']
    with open(data / 'p.json') as f:
        assert json.load(f)['classes'] == {'GO': 5, 'STOP': 5}


# --- the session's bag (record.launch bag:=true) ----------------------------------------

def test_bag_prefix_is_checked_like_the_project_files(tmp_path):
    from sk_tracking.data.project import bag_prefix
    data = tmp_path / 'data'
    assert bag_prefix(str(data), 'p') == str(data / 'p')
    with pytest.raises(projects.DatasetError, match='plain file name'):
        bag_prefix(str(data), '../leak')
    with pytest.raises(projects.DatasetError, match='bag file name .* bytes long'):
        bag_prefix(str(data), 'p' * 230)  # fits a .json, not with the bag's date suffix
    (tmp_path / 'afile').write_text('')
    with pytest.raises(projects.DatasetError, match='not a folder'):
        bag_prefix(str(tmp_path / 'afile'), 'p')


@pytest.mark.parametrize('data_dir, project, name', [('data', '../leak', 'project'), ('afile', 'p', 'data_dir')])
def test_bag_recorder_refuses_a_bag_outside_before_recording(tmp_path, data_dir, project, name):
    import subprocess
    import sys
    (tmp_path / 'afile').write_text('')
    script = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'scripts', 'bag_recorder.py')
    proc = subprocess.run([sys.executable, script, str(tmp_path / data_dir), project, 'H_Topic'],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and 'parameter %s' % name in proc.stderr, proc.stderr
    assert sorted(os.listdir(tmp_path)) == ['afile']  # no data folder made, no bag anywhere
