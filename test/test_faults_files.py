"""Faults in files and messages, at the library level: bad Holistic values, bad dataset CSVs
for the trainer, torn CSVs after a kill, damaged or foreign model bundles, a full disk.

Each test removes one protection's reason to exist: it fails when the check is taken out.
"""

import json
import os
import subprocess
import sys
import warnings
import zipfile

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import synthetic  # noqa: E402

from sk_tracking.data import dataset  # noqa: E402
from sk_tracking.data import dataset_writer
from sk_tracking.data import project
from sk_tracking.data import validation
from sk_tracking.data.dataset import DatasetWarning, read_dataset  # noqa: E402
from sk_tracking.data.project import DatasetError
from sk_tracking.learning import bundle as bundles  # noqa: E402
from sk_tracking.learning import models_folder  # noqa: E402
from sk_tracking.learning.training import train
from sk_tracking.perception.layout import Layout, LayoutError  # noqa: E402

ROOT = os.path.dirname(HERE)
LAYOUT = Layout(('right_hand', 'left_hand', 'pose'))


def spread(start, n=132):
    """``n`` values from ``start`` up: a row whose landmarks do not all sit in one point."""
    return list(start + np.arange(n) / 1000.0)


def good_message_values():
    rng = np.random.default_rng(3)
    landmarks = {'right_hand': rng.uniform(0.2, 0.8, (21, 4)), 'left_hand': None,
                 'pose': rng.uniform(0.2, 0.8, (33, 4))}
    return LAYOUT.pack(landmarks)


# --- Holistic values (every consumer reads through Layout.unpack via HolisticReader) ---

def test_h_key_of_the_wrong_length_is_refused():
    h_key, present = good_message_values()
    with pytest.raises(LayoutError, match='H_Key has 296 values, layout right_hand,left_hand,pose needs 300'):
        LAYOUT.unpack(h_key[:-4], present)


@pytest.mark.parametrize('bad', [float('nan'), float('inf'), -float('inf')])
def test_non_finite_values_are_refused(bad):
    h_key, present = good_message_values()
    h_key[7] = bad
    with pytest.raises(LayoutError, match='H_Key value 7 is .* \\(not finite\\)'):
        LAYOUT.unpack(h_key, present)


def test_unknown_part_names_are_refused():
    with pytest.raises(LayoutError, match="unknown part 'tail'"):
        Layout(('right_hand', 'tail'))


def test_absent_flag_with_non_zero_values_is_refused():
    h_key, present = good_message_values()
    present[0] = False  # right hand values are there, the flag says absent
    with pytest.raises(LayoutError, match='part right_hand is flagged absent but has non-zero values'):
        LAYOUT.unpack(h_key, present)


def test_present_flags_of_the_wrong_length_are_refused():
    h_key, present = good_message_values()
    with pytest.raises(LayoutError, match='present has 2 flags for 3 parts'):
        LAYOUT.unpack(h_key, present[:2])


def test_a_consistent_message_still_reads():
    h_key, present = good_message_values()
    got = LAYOUT.unpack(h_key, present)
    assert got['left_hand'] is None and got['pose'].shape == (33, 4)


# --- dataset CSVs given to the trainer ---

@pytest.fixture
def good_csv(tmp_path):
    return synthetic.write_project(str(tmp_path), 'p', per_class=12, n_sources=2)


def lines_of(path):
    with open(path) as f:
        return f.read().splitlines()


def write_lines(path, lines, final_newline=True):
    with open(path, 'w') as f:
        f.write('\n'.join(lines) + ('\n' if final_newline else ''))


def test_truncated_rows_are_refused_with_their_line_numbers(good_csv):
    lines = lines_of(good_csv)
    lines[3] = ','.join(lines[3].split(',')[:50])
    lines[9] = ','.join(lines[9].split(',')[:2])
    write_lines(good_csv, lines)
    with pytest.raises(DatasetError, match='2 bad rows.*line 4: row has 49 values, the header has 132 '
                                           r'\(truncated\); line 10: row has 1 values'):
        read_dataset(good_csv)


def test_non_numeric_cells_are_refused_with_line_and_column(good_csv):
    lines = lines_of(good_csv)
    cells = lines[5].split(',')
    cells[8] = 'oops'
    lines[5] = ','.join(cells)
    write_lines(good_csv, lines)
    with pytest.raises(DatasetError, match="line 6: column v2 is 'oops', not a finite number"):
        read_dataset(good_csv)


def test_empty_class_is_refused_not_trained_as_nan(good_csv):
    lines = lines_of(good_csv)
    lines[2] = ',' + lines[2].split(',', 1)[1]
    write_lines(good_csv, lines)
    with pytest.raises(DatasetError, match='line 3: empty class'):
        read_dataset(good_csv)


def test_a_foreign_header_is_refused(tmp_path):
    path = str(tmp_path / 'sales.csv')
    write_lines(path, ['date,amount,region', '2026-01-01,3,north'])
    with pytest.raises(DatasetError, match='the first column must be "class"'):
        read_dataset(path)
    path = str(tmp_path / 'wide.csv')
    write_lines(path, ['class,' + ','.join('c%d' % i for i in range(132)), 'A,' + ','.join(['0.5'] * 132)])
    with pytest.raises(DatasetError, match="column 2 is 'c0', expected 'x1'"):
        read_dataset(path)


def test_an_empty_file_is_refused(tmp_path):
    path = str(tmp_path / 'empty.csv')
    open(path, 'w').close()
    with pytest.raises(DatasetError, match='the file is empty'):
        read_dataset(path)


def test_one_class_only_is_refused_by_the_train_command(tmp_path):
    path = synthetic.write_project(str(tmp_path), 'one', classes=('GO',), per_class=20)
    out = subprocess.run([sys.executable, '-m', 'sk_tracking', 'train', '--csv', path, '--data-dir', str(tmp_path),
                          '--algorithms', 'lr'], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert out.returncode != 0
    assert 'need at least two classes to train' in out.stderr + out.stdout
    assert not os.path.isdir(models_folder.models_dir(str(tmp_path))) or not os.listdir(models_folder.models_dir(str(tmp_path)))


def test_a_torn_last_line_is_dropped_with_a_warning_naming_it(good_csv):
    n_rows = len(lines_of(good_csv)) - 1
    with open(good_csv, 'a') as f:
        f.write('GO,0.5,0.4,0.')  # the recorder was killed in the middle of a row
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        data = read_dataset(good_csv)
    assert len(data.y) == n_rows
    assert [str(w.message) for w in caught if issubclass(w.category, DatasetWarning)] == [
        '%s: line %d: %s' % (good_csv, n_rows + 2, dataset.PARTIAL_LINE)]
    problems, rows = validation.validate(good_csv)
    assert problems == [dataset.Problem(n_rows + 2, dataset.PARTIAL_LINE)] and rows == n_rows


def test_a_torn_line_in_the_middle_is_not_forgiven(good_csv):
    lines = lines_of(good_csv)
    lines.insert(4, 'GO,0.5,0.4,0.')
    write_lines(good_csv, lines)
    with pytest.raises(DatasetError, match='line 5: row has 3 values'):
        read_dataset(good_csv)


def test_the_writer_cuts_a_torn_last_line_before_appending(tmp_path):
    layout = Layout(('pose',))
    path = str(tmp_path / 'p.csv')
    with dataset_writer.DatasetWriter(path, layout, 'a') as w:
        w.write('A', spread(0.5))
    with open(path, 'a') as f:
        f.write('A,0.5,0.')
    w = dataset_writer.DatasetWriter(path, layout, 'b')
    assert 'cut the partial last line 3' in w.repaired
    w.write('B', spread(0.25))
    w.close()
    assert validation.validate(path) == ([], 2)


# --- model bundles ---

@pytest.fixture(scope='module')
def trained():
    return train(synthetic.dataset(per_class=15), algorithms='lr', cv_folds=0)


def test_a_truncated_bundle_is_refused(trained, tmp_path):
    path = bundles.Bundle.from_training(trained).save(os.path.join(models_folder.models_dir(str(tmp_path)), 'm'))
    data = open(path, 'rb').read()
    with open(path, 'wb') as f:
        f.write(data[:len(data) // 2])
    with pytest.raises(bundles.BundleError, match='m.skops.*not a model bundle|m.*not a model bundle'):
        bundles.load('m', str(tmp_path))


def test_a_bundle_with_a_flipped_model_byte_is_refused(trained, tmp_path):
    path = bundles.Bundle.from_training(trained).save(os.path.join(models_folder.models_dir(str(tmp_path)), 'm'))
    with zipfile.ZipFile(path) as z:
        members = {n: z.read(n) for n in z.namelist()}
    name = next(n for n in members if not n.endswith('.json'))
    model = bytearray(members[name])
    model[len(model) // 2] ^= 0xFF
    members[name] = bytes(model)
    with zipfile.ZipFile(path, 'w') as z:
        for n, b in members.items():
            z.writestr(n, b)
    with pytest.raises(bundles.BundleError, match='checksum .* does not match its metadata'):
        bundles.load('m', str(tmp_path))


def test_a_bundle_for_other_parts_is_refused_naming_both(trained, tmp_path):
    path = bundles.Bundle.from_training(trained).save(os.path.join(models_folder.models_dir(str(tmp_path)), 'm'))
    loaded = bundles.load(path, str(tmp_path))
    with pytest.raises(bundles.LayoutMismatchError,
                       match='trained on pose .* but the data carries right_hand,left_hand .*missing pose'):
        loaded.check_layout(Layout(('right_hand', 'left_hand')))


# --- a full disk under the writer (a real 64 KiB tmpfs) ---

@pytest.fixture
def tiny_disk(tmp_path):
    mount_point = str(tmp_path / 'tiny')
    os.makedirs(mount_point)
    out = subprocess.run(['mount', '-t', 'tmpfs', '-o', 'size=64k', 'tmpfs', mount_point],
                         capture_output=True, text=True)
    if out.returncode != 0:
        pytest.skip('cannot mount a tmpfs here (%s): the disk-full case needs root and mount'
                    % out.stderr.strip())
    try:
        yield mount_point
    finally:
        subprocess.run(['umount', '-l', mount_point], check=False)


def test_disk_full_stops_with_a_clear_error_and_leaves_only_whole_rows(tiny_disk):
    layout = Layout(('pose',))
    path = os.path.join(tiny_disk, 'p.csv')
    w = dataset_writer.DatasetWriter(path, layout, 'fill', flush_period_s=1000)
    written = 0
    with pytest.raises(project.WriteFailedError, match='No space left on device.*recording stops'):
        for i in range(10000):
            w.write('A', spread(0.123456789 + i))
            written += 1
            if written % 10 == 0:
                w.flush()
    # Every later call fails the same way at once: nothing retries in a loop.
    with pytest.raises(project.WriteFailedError):
        w.write('A', spread(0.5))
    w.close()
    assert 0 < w.rows_written < written
    assert w.lost_rows >= 1 and w.rows_written + w.lost_rows == written
    problems, n_rows = validation.validate(path)
    assert problems == [] and n_rows == w.rows_written
    assert json.load(open(os.path.join(tiny_disk, 'p.json')))['classes'] == {'A': n_rows}


def test_a_disk_too_full_for_the_header_leaves_no_project_file(tiny_disk):
    with open(os.path.join(tiny_disk, 'filler'), 'wb', buffering=0) as f:
        try:
            while True:
                f.write(b'x' * 512)
        except OSError:
            pass  # the disk is full now
    path = os.path.join(tiny_disk, 'p.csv')
    with pytest.raises(project.WriteFailedError, match='No space left on device'):
        dataset_writer.DatasetWriter(path, Layout(('pose',)), 'fill')
    assert sorted(os.listdir(tiny_disk)) == ['filler']
