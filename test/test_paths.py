"""sk_tracking.core.paths: every write is checked against the data directory and is whole or absent."""

import json
import os

import pytest

from sk_tracking.core import paths
from sk_tracking.core.paths import OutsideDataDirError, PathError


def test_relative_path_resolves_under_data_dir(tmp_path):
    assert paths.writable_path('models/x.skbundle', tmp_path) == str(tmp_path / 'models' / 'x.skbundle')


def test_absolute_path_outside_is_refused(tmp_path):
    with pytest.raises(OutsideDataDirError, match='outside the data directory'):
        paths.writable_path('/etc/x', tmp_path / 'data', what='bundle')


def test_dotdot_escape_is_refused(tmp_path):
    (tmp_path / 'data').mkdir()
    with pytest.raises(OutsideDataDirError, match='bundle path'):
        paths.writable_path('../outside/x', tmp_path / 'data', what='bundle')


def test_symlinked_file_pointing_outside_is_refused(tmp_path):
    data = tmp_path / 'data'
    data.mkdir()
    outside = tmp_path / 'victim.csv'
    outside.write_text('keep\n')
    (data / 'proj.csv').symlink_to(outside)
    with pytest.raises(OutsideDataDirError, match='victim.csv'):
        paths.writable_path('proj.csv', data, what='dataset')


def test_symlinked_folder_pointing_outside_is_refused(tmp_path):
    data = tmp_path / 'data'
    data.mkdir()
    (tmp_path / 'elsewhere').mkdir()
    (data / 'models').symlink_to(tmp_path / 'elsewhere')
    with pytest.raises(OutsideDataDirError):
        paths.writable_path('models/x.skbundle', data)


def test_symlink_inside_resolves_to_its_target(tmp_path):
    (tmp_path / 'real.csv').write_text('')
    (tmp_path / 'link.csv').symlink_to(tmp_path / 'real.csv')
    assert paths.writable_path('link.csv', tmp_path) == str(tmp_path / 'real.csv')


def test_outside_is_accepted_when_allowed(tmp_path):
    target = tmp_path / 'out' / 'x.json'
    assert paths.writable_path(str(target), tmp_path / 'data', allow_outside=True) == str(target)


def test_existing_folder_is_refused(tmp_path):
    (tmp_path / 'proj.csv').mkdir()
    with pytest.raises(PathError, match='is a folder'):
        paths.writable_path('proj.csv', tmp_path, what='dataset')


def test_trailing_separator_is_refused(tmp_path):
    with pytest.raises(PathError, match='names a folder'):
        paths.writable_path('reports/', tmp_path, what='report')


def test_overlong_file_name_is_refused(tmp_path):
    with pytest.raises(PathError, match='file system allows'):
        paths.writable_path('p' * 300 + '.csv', tmp_path, what='dataset')


def test_parent_that_is_a_file_is_refused(tmp_path):
    (tmp_path / 'afile').write_text('')
    with pytest.raises(PathError, match='is not a folder'):
        paths.writable_path('afile/x.png', tmp_path, what='confusion matrix')


def test_data_dir_that_is_a_file_is_refused(tmp_path):
    (tmp_path / 'afile').write_text('')
    with pytest.raises(PathError, match='data directory .*afile is not a folder$') as error:
        paths.writable_path('x.csv', tmp_path / 'afile')
    assert 'cannot be created' not in str(error.value)
    with pytest.raises(PathError, match='cannot be created'):
        paths.check_data_dir(tmp_path / 'afile' / 'sub')


def test_empty_and_nul_paths_are_refused(tmp_path):
    with pytest.raises(PathError, match='no report path'):
        paths.writable_path('', tmp_path, what='report')
    with pytest.raises(PathError, match='NUL'):
        paths.writable_path('a\x00b', tmp_path)


@pytest.mark.skipif(os.geteuid() == 0, reason='root ignores file permissions')
def test_read_only_folder_is_refused(tmp_path):
    folder = tmp_path / 'ro'
    folder.mkdir()
    folder.chmod(0o500)
    try:
        with pytest.raises(PathError, match='no write permission'):
            paths.writable_path('ro/x.json', tmp_path)
    finally:
        folder.chmod(0o700)


def test_atomic_write_replaces_whole_file(tmp_path):
    target = tmp_path / 'sub' / 'r.json'
    paths.atomic_write_text(str(target), 'new')
    assert target.read_text() == 'new'
    assert os.listdir(tmp_path / 'sub') == ['r.json']


def test_atomic_write_failure_keeps_old_file_and_leaves_no_temp(tmp_path):
    target = tmp_path / 'r.json'
    target.write_text('old')
    with pytest.raises(RuntimeError):
        with paths.atomic_write(str(target)) as handle:
            handle.write('half')
            raise RuntimeError('boom')
    assert target.read_text() == 'old'
    assert os.listdir(tmp_path) == ['r.json']


def test_atomic_write_failure_leaves_nothing_when_new(tmp_path):
    with pytest.raises(RuntimeError):
        with paths.atomic_write(str(tmp_path / 'n.png'), 'wb') as handle:
            handle.write(b'half')
            raise RuntimeError('boom')
    assert os.listdir(tmp_path) == []


def test_atomic_write_gives_umask_mode(tmp_path):
    target = tmp_path / 'm.txt'
    paths.atomic_write_bytes(str(target), b'x')
    umask = os.umask(0)
    os.umask(umask)
    assert (target.stat().st_mode & 0o777) == (0o666 & ~umask)


# --- commands that write project files: augment's --allow-outside ----------------------

def _recorded_takes(folder):
    """A per-frame right-hand dataset with one source per take (synthetic motions)."""
    import numpy as np

    import motion_models as mm
    import motion_synthetic as ms
    from sk_tracking.perception.layout import Layout
    from sk_tracking.data.dataset_writer import save_dataset
    recordings = mm.seed_recordings(ms.synthetic_hand())
    X, y, sources = [], [], []
    for rec in recordings:
        sources.append({'name': rec.name, 'first_row': len(y), 'n_rows': len(rec.frames)})
        X.extend(f.ravel() for f in rec.frames)
        y.extend([rec.label] * len(rec.frames))
    csv_path = os.path.join(str(folder), 'takes.csv')
    save_dataset(csv_path, np.asarray(X), y, Layout(('right_hand',)))
    with open(os.path.join(str(folder), 'takes.json'), 'w') as f:
        json.dump({'format': 1, 'project': 'takes', 'parts': ['right_hand'], 'sources': sources}, f)
    return csv_path


def test_augment_allow_outside_writes_through_a_link_and_keeps_metadata_in_the_data_dir(tmp_path, capsys):
    from sk_tracking import cli, motion
    data, elsewhere = tmp_path / 'data', tmp_path / 'elsewhere'
    data.mkdir()
    elsewhere.mkdir()
    (data / 'm.csv').symlink_to(elsewhere / 'gen.csv')
    takes = _recorded_takes(tmp_path)
    argv = ['augment', '--input', takes, '--project', 'm', '--data-dir', str(data), '--samples', '2']
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and '--allow-outside' in err and str(elsewhere / 'gen.csv') in err
    assert os.listdir(elsewhere) == []
    assert cli.main(argv + ['--allow-outside']) == 0
    capsys.readouterr()
    assert os.listdir(elsewhere) == ['gen.csv']  # no temporary file, no metadata beside the target
    loaded = motion.load_motion_dataset(str(data / 'm.csv'))  # metadata found beside the link
    with open(str(data / 'm.json')) as f:
        classes = json.load(f)['classes']
    assert len(loaded.y) > 0 and sum(classes.values()) == len(loaded.y)
