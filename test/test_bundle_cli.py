"""``models list`` and ``predict`` with good, old and broken bundles: one clear line, no traceback."""

import hashlib
import json
import os
import subprocess
import sys
import zipfile

import pytest
import synthetic

from sk_tracking import cli
from sk_tracking.data.dataset import Dataset
from sk_tracking.data.dataset_writer import save_dataset
from sk_tracking.learning.bundle import Bundle
from sk_tracking.learning.models_folder import models_dir
from sk_tracking.learning.training import train
from sk_tracking.perception.layout import Layout

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@pytest.fixture(scope='module')
def hand_result():
    """A one-hand (right_hand, 84 values) model: the width either hand could have."""
    pose = synthetic.dataset()
    return train(Dataset(pose.X[:, :84], pose.y, Layout(('right_hand',)), None, {}, ''), algorithms='lr')


def run_cli(capsys, *argv):
    code = cli.main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_predict_reads_a_bare_84_column_csv_with_the_bundle_parts(hand_result, tmp_path, capsys):
    data_dir = str(tmp_path)
    Bundle.from_training(hand_result).save(os.path.join(models_dir(data_dir), 'hand'))
    pose = synthetic.dataset(seed=2)
    csv = save_dataset(str(tmp_path / 'bare.csv'), pose.X[:12, :84], pose.y[:12], Layout(('right_hand',)))
    meta = os.path.splitext(csv)[0] + '.json'
    if os.path.exists(meta):
        os.unlink(meta)  # the original project's CSVs have no metadata
    code, out, err = run_cli(capsys, 'predict', '--model', 'hand', '--data-dir', data_dir, '--csv', csv, '--json')
    assert code == 0, err
    doc = json.loads(out)
    assert len(doc['predictions']) == 12 and doc['accuracy'] is not None
    # --parts still wins, and a wrong one is refused naming it
    code, _, err = run_cli(capsys, 'predict', '--model', 'hand', '--data-dir', data_dir, '--csv', csv,
                           '--parts', 'left_hand')
    assert code == 2 and 'right_hand' in err and 'left_hand' in err


def test_models_list_names_each_unusable_bundle_and_gives_checksums(hand_result, tmp_path, capsys):
    data_dir = str(tmp_path)
    good = Bundle.from_training(hand_result).save(os.path.join(models_dir(data_dir), 'good'))
    with zipfile.ZipFile(good) as z:
        members = {n: z.read(n) for n in z.namelist()}
    meta = json.loads(members['meta.json'])
    broken = dict(members, **{'meta.json': json.dumps(dict(meta, parts=5)).encode()})
    with zipfile.ZipFile(os.path.join(models_dir(data_dir), 'edited.skbundle'), 'w') as z:
        for n, b in broken.items():
            z.writestr(n, b)
    code, out, err = run_cli(capsys, 'models', 'list', '--data-dir', data_dir, '--json')
    assert code == 0, err
    entries = {e['name']: e for e in json.loads(out)}
    assert entries['good']['sha256'] == hashlib.sha256(members['SHA256SUMS']).hexdigest()
    assert entries['good']['format'] == 2 and entries['good']['parts'] == ['right_hand']
    assert 'meta.json checksum' in entries['edited']['error']
    code, out, _ = run_cli(capsys, 'models', 'list', '--data-dir', data_dir)
    assert code == 0
    lines = {line.split()[0]: line for line in out.splitlines()}
    assert 'unusable: meta.json checksum' in lines['edited']
    # the checksum from the listing is the one predict --sha256 checks
    code, _, err = run_cli(capsys, 'predict', '--model', 'good', '--data-dir', data_dir, '--csv', 'none.csv',
                           '--sha256', entries['good']['sha256'])
    assert code == 2 and 'none.csv: no such file' in err
    code, _, err = run_cli(capsys, 'predict', '--model', 'good', '--data-dir', data_dir, '--csv', 'none.csv',
                           '--sha256', '0' * 64)
    assert code == 2 and 'does not match the expected checksum' in err


def test_a_format_1_bundle_predicts_with_a_retrain_warning(hand_result, tmp_path, capsys):
    import skops.io as sio
    data_dir = str(tmp_path)
    b = Bundle.from_training(hand_result)
    model = sio.dumps(b.model)
    meta = dict(b.meta(), format=1, sha256=hashlib.sha256(model).hexdigest())
    os.makedirs(models_dir(data_dir))
    with zipfile.ZipFile(os.path.join(models_dir(data_dir), 'old.skbundle'), 'w') as z:
        z.writestr('meta.json', json.dumps(meta))
        z.writestr('model.skops', model)
    pose = synthetic.dataset(seed=2)
    csv = save_dataset(str(tmp_path / 'hand.csv'), pose.X[:5, :84], pose.y[:5], Layout(('right_hand',)))
    code, out, err = run_cli(capsys, 'predict', '--model', 'old', '--data-dir', data_dir, '--csv', csv,
                             '--parts', 'right_hand')
    assert code == 0, err
    assert 'warning: bundle format 1' in err and 'retrain' in err
    assert 'accuracy:' in out
    code, out, _ = run_cli(capsys, 'models', 'list', '--data-dir', data_dir)
    assert '(format 1: retrain)' in out


@pytest.mark.system
def test_the_real_command_gives_one_line_for_a_bundle_whose_metadata_is_a_list(tmp_path):
    models = tmp_path / 'models'
    models.mkdir()
    payload = {'meta.json': b'[1, 2]', 'model.skops': b'x'}
    sums = ''.join('%s  %s\n' % (hashlib.sha256(payload[n]).hexdigest(), n) for n in sorted(payload))
    with zipfile.ZipFile(str(models / 'list.skbundle'), 'w') as z:
        for n, b in payload.items():
            z.writestr(n, b)
        z.writestr('SHA256SUMS', sums)
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get('PYTHONPATH', ''))
    for argv in (['models', 'list'], ['predict', '--model', 'list', '--csv', 'x.csv']):
        out = subprocess.run([sys.executable, '-m', 'sk_tracking'] + argv + ['--data-dir', str(tmp_path)],
                             capture_output=True, text=True, timeout=120, env=env)
        assert 'Traceback' not in out.stderr, out.stderr
        if argv[0] == 'predict':
            assert out.returncode == 2
            assert out.stderr.strip().splitlines() == [
                'sk_tracking predict: %s: bad metadata: meta.json must be a JSON object, got list'
                % (models / 'list.skbundle')]
        else:
            assert out.returncode == 0 and 'unusable: bad metadata' in out.stdout
