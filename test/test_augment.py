"""The Bézier data generator and the augment / train-motion commands.

The recorded motions here are synthetic (``motion_synthetic``: a made-up hand moved
along made-up paths); the generator and the commands see them as a recording.
"""

import json
import os

import motion_models as mm
import motion_synthetic as ms
import numpy as np
import pytest

from sk_tracking import cli, motion
from sk_tracking.data.dataset_writer import save_dataset
from sk_tracking.motion import augmentation as augment
from sk_tracking.perception.landmarks import Hand
from sk_tracking.perception.layout import Layout


def _recording(kind='swipe_left', n_s=0.7):
    frames = ms.perform(kind, ms.synthetic_hand(), (0.45, 0.5), 30, n_s, 3.5, rng=np.random.default_rng(1))
    return augment.Recording('take', kind, frames, 30.0)


def test_the_curve_starts_and_ends_on_the_recording_and_passes_through_the_sampled_frames():
    rec = _recording()
    curve, (i1, i2) = augment.bezier_through(rec.frames, np.random.default_rng(0))
    n = len(rec.frames)
    assert 0 < i1 < i2 < n - 1
    points = curve.evaluate_multi(np.asfortranarray([0.0, i1 / (n - 1), i2 / (n - 1), 1.0])).T
    for point, index in zip(points, (0, i1, i2, n - 1)):
        assert np.allclose(point, rec.frames[index, :, :3].ravel(), atol=1e-9)


def test_every_sample_is_unique_but_the_same_motion():
    rec = _recording('swipe_up')
    rng = np.random.default_rng(3)
    samples = [augment.generate_sample(rec, rng) for _ in range(20)]
    assert len({(len(s), round(float(s[0, 0, 0]), 6), round(float(s[-1, 0, 1]), 6)) for s in samples}) == 20
    palm = float(np.median(motion.palm_length(rec.frames)))
    for s in samples:
        net = (s[-1, Hand.WRIST, :2] - s[0, Hand.WRIST, :2]) / palm
        assert net[1] < -2.0 and abs(net[0]) < 0.5  # up (image -y), about as far, not sideways
        palms = motion.palm_length(s)  # the hand keeps its size (up to the jitter)
        assert abs(np.median(palms) - palm) < 0.1 * palm and np.allclose(palms, palm, rtol=0.2)


def test_still_samples_drift_no_faster_than_asked():
    rec = augment.Recording('rest', 'still', ms.perform('still', ms.synthetic_hand(), (0.5, 0.5), 30, 1.6), 30.0)
    rng = np.random.default_rng(5)
    palm = float(motion.palm_length(rec.frames[0]))
    speeds = []
    for _ in range(30):
        s = augment.generate_sample(rec, rng, drift_palms_per_s=0.6, jitter=0.0)
        speeds.append(np.linalg.norm(s[-1, 0, :2] - s[0, 0, :2]) / palm / ((len(s) - 1) / 30.0))
    assert 0.2 < max(speeds) <= 0.7  # 0.6 asked, plus the recording's own jitter


def test_windows_end_in_rest_after_the_whole_motion():
    rec = _recording('swipe_right')
    row = augment.embed_in_window(rec.frames, 30.0, 1.5, 30, np.random.default_rng(0), rest_after_s=(0.2, 0.2))
    frames = row.reshape(30, 21, 4)
    assert np.allclose(frames[-1, 0, :2], rec.frames[-1, 0, :2], atol=0.01)
    assert np.allclose(frames[0, 0, :2], rec.frames[0, 0, :2], atol=0.01)


def _write_recording(folder):
    """A per-frame project CSV (right hand only) with one source per take, as the recorder writes."""
    recordings = mm.seed_recordings(ms.synthetic_hand())
    layout = Layout(('right_hand',))
    X, y, sources = [], [], []
    for rec in recordings:
        sources.append({'name': rec.name, 'first_row': len(y), 'n_rows': len(rec.frames)})
        X.extend(f.ravel() for f in rec.frames)
        y.extend([rec.label] * len(rec.frames))
    csv_path = os.path.join(folder, 'takes.csv')
    save_dataset(csv_path, np.asarray(X), y, layout)
    with open(os.path.join(folder, 'takes.json'), 'w') as f:
        json.dump({'format': 1, 'project': 'takes', 'parts': ['right_hand'], 'sources': sources}, f)
    return csv_path, recordings


def test_augment_then_train_motion_commands(tmp_path, capsys):
    data_dir = str(tmp_path / 'data')
    csv_path, recordings = _write_recording(str(tmp_path))
    assert cli.main(['augment', '--input', csv_path, '--project', 'moves', '--data-dir', data_dir,
                     '--samples', '30', '--seed', '2']) == 0
    out_csv = os.path.join(data_dir, 'moves.csv')
    with open(out_csv) as f:
        header = f.readline().strip().split(',')
    assert header[:5] == ['class', 'x1', 'y1', 'z1', 'v1'] and header[-1] == 'v%d' % (30 * 21)
    with open(os.path.join(data_dir, 'moves.json')) as f:
        meta = json.load(f)
    assert (meta['kind'], meta['n_frames'], meta['window_s']) == ('motion', 30, 1.5)
    assert meta['classes'] == {c: 60 for c in sorted(motion.MOTION_CLASSES)}
    assert [s['name'].split('#')[0] for s in meta['sources']] == [r.name for r in recordings]
    assert all(s['n_rows'] == 30 for s in meta['sources'])

    assert cli.main(['train-motion', '--csv', out_csv, '--data-dir', data_dir, '--algorithms', 'lr']) == 0
    printed = capsys.readouterr().out
    assert 'chosen: lr' in printed and 'bundle: ' in printed
    bundle, window_s, n_frames = motion.load_motion_bundle('moves', data_dir)
    assert (window_s, n_frames) == (1.5, 30)
    assert sorted(bundle.classes) == sorted(motion.MOTION_CLASSES)
    assert bundle.metrics['accuracy'] >= 0.9
    frames, stamps, _ = ms.sequence(['circle_ccw', 'swipe_down'], ms.synthetic_hand(0.07), rest_s=2.0,
                                    rng=np.random.default_rng(9))
    assert [n for _, n, _ in mm.fired(bundle.model, frames, stamps)] == ['circle_ccw', 'swipe_down']


def test_augment_refuses_a_dataset_without_hands(tmp_path, capsys):
    layout = Layout(('pose',))
    csv_path = str(tmp_path / 'pose.csv')
    save_dataset(csv_path, np.ones((10, layout.n_values)), ['a'] * 10, layout)
    assert cli.main(['augment', '--input', csv_path, '--project', 'x', '--data-dir', str(tmp_path)]) == 2
    assert 'no hand' in capsys.readouterr().err


def test_train_motion_refuses_a_per_frame_dataset(tmp_path, capsys):
    csv_path, _ = _write_recording(str(tmp_path))
    assert cli.main(['train-motion', '--csv', csv_path, '--data-dir', str(tmp_path)]) == 2
    assert 'not a motion dataset' in capsys.readouterr().err


def test_a_pose_bundle_is_not_a_motion_model(tmp_path):
    import synthetic
    from sk_tracking.learning.bundle import Bundle
    from sk_tracking.learning.training import train
    Bundle.from_training(train(synthetic.dataset(), algorithms='lr')).save(str(tmp_path / 'models' / 'pose'))
    with pytest.raises(motion.MotionError, match='not a motion model'):
        motion.load_motion_bundle('pose', str(tmp_path))


def test_augment_and_train_motion_outputs_stay_in_the_data_dir(tmp_path, capsys):
    data = tmp_path / 'data'
    data.mkdir()
    csv_path, _ = _write_recording(str(tmp_path))
    (tmp_path / 'victim.csv').write_text('keep\n')
    (data / 'moves.csv').symlink_to(tmp_path / 'victim.csv')
    assert cli.main(['augment', '--input', csv_path, '--project', 'moves', '--data-dir', str(data),
                     '--samples', '2']) == 2
    assert 'outside the data directory' in capsys.readouterr().err
    assert (tmp_path / 'victim.csv').read_text() == 'keep\n'
    assert cli.main(['augment', '--input', csv_path, '--project', 'm' * 300, '--data-dir', str(data),
                     '--samples', '2']) == 2
    assert 'too long' in capsys.readouterr().err
    assert cli.main(['augment', '--input', csv_path, '--project', 'ok', '--data-dir', str(data),
                     '--samples', '3']) == 0
    capsys.readouterr()
    for out in ('/etc/sk_motion', '../outside/m'):
        assert cli.main(['train-motion', '--csv', str(data / 'ok.csv'), '--data-dir', str(data),
                         '--algorithms', 'lr', '--out', out]) == 2
        assert 'bundle path' in capsys.readouterr().err
    assert not (tmp_path / 'outside').exists() and not os.path.exists('/etc/sk_motion.skbundle')


def test_a_motion_dataset_with_an_out_of_range_value_is_refused_by_line(tmp_path, capsys):
    data = str(tmp_path)
    csv_path, _ = _write_recording(data)
    assert cli.main(['augment', '--input', csv_path, '--project', 'mv', '--data-dir', data, '--samples', '3']) == 0
    path = os.path.join(data, 'mv.csv')
    lines = open(path).read().splitlines()
    cells = lines[4].split(',')
    cells[10] = '1e308'
    lines[4] = ','.join(cells)
    open(path, 'w').write('\n'.join(lines) + '\n')
    capsys.readouterr()
    assert cli.main(['train-motion', '--csv', path, '--data-dir', data, '--algorithms', 'lr']) == 2
    assert "line 5: column y3 is '1e308', out of range" in capsys.readouterr().err
