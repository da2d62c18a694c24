"""Issue #21, "Nothing moves without a person": "nobody" is never a class.

A frame whose parts are absent, all zero, or have every landmark in one point is never
recorded (``DatasetWriter``, so ``record`` and the ``listener`` node), never trained on
(refused by CSV line, or left out with ``--drop-empty``) and never classified (the
detector library and ``predict``), whatever a bundle's metadata says. Each test fails
when the protection it names is taken out. The registry video's end-to-end case is in
``test_nobody_media.py``; the ROS case in ``nobody_no_motion.test``.
"""

import csv
import json
import os

import numpy as np
import pytest
import synthetic

from sk_tracking import cli
from sk_tracking.data import dataset_writer
from sk_tracking.data.dataset import read_dataset
from sk_tracking.learning.algorithms import TrainingError
from sk_tracking.learning.bundle import Bundle, load
from sk_tracking.learning.models_folder import models_dir
from sk_tracking.learning.detector import Detector
from sk_tracking.learning.trainer import train_to_bundle
from sk_tracking.learning.training import train
from sk_tracking.learning.training_rows import nobody_rows, required_parts
from sk_tracking.perception.layout import (ABSENT, ALL_ZERO, NOBODY, ONE_POINT, POINT_TOLERANCE, Layout,
                                           part_problem)

POSE = synthetic.POSE
HOLISTIC = Layout(('right_hand', 'left_hand', 'pose'))


def a_part(n, seed=0):
    """A part as MediaPipe returns one: landmarks spread over the image."""
    rng = np.random.default_rng(seed)
    values = np.zeros((n, 4))
    values[:, :2] = rng.uniform(0.3, 0.7, (n, 2))
    values[:, 2] = rng.uniform(-0.1, 0.1, n)
    values[:, 3] = 0.9
    return values


def one_point(n, x=0.5, y=0.4):
    """A part whose every landmark sits in one point (not zero: a broken sender)."""
    return np.tile([x, y, 0.0, 0.9], (n, 1))


# --- the one check ---------------------------------------------------------------

def test_part_problem_names_absent_zero_and_one_point_parts():
    assert part_problem(None) == ABSENT
    assert part_problem(np.zeros((33, 4))) == ALL_ZERO
    assert part_problem(one_point(33)) == ONE_POINT
    assert part_problem(a_part(33)) == ''
    assert part_problem(a_part(21)) == ''


def test_one_point_has_a_tolerance_and_a_tiny_real_part_is_outside_it():
    jitter = one_point(21)
    jitter[:, :2] += np.random.default_rng(1).uniform(0, POINT_TOLERANCE, (21, 2))
    assert part_problem(jitter) == ONE_POINT
    # a hand 3 pixels across on a 1000-pixel image is far wider than the tolerance
    small = one_point(21)
    small[:, 0] += np.linspace(0, 0.003, 21)
    assert part_problem(small) == ''
    # spread in x alone (a line, not a point) is a part
    line = one_point(21)
    line[:, 0] += np.linspace(0, 10 * POINT_TOLERANCE, 21)
    assert part_problem(line) == ''
    # z and visibility do not make a point a part
    deep = one_point(21)
    deep[:, 2] = np.linspace(-0.5, 0.5, 21)
    assert part_problem(deep) == ONE_POINT


def test_part_problem_takes_many_frames_at_once():
    frames = np.stack([a_part(33), np.zeros((33, 4)), one_point(33)])
    assert part_problem(frames).tolist() == ['', ALL_ZERO, ONE_POINT]


def test_frame_problems_finds_nobody_degenerate_and_missing_parts():
    hand = a_part(21)
    assert HOLISTIC.frame_problem({'pose': a_part(33)}) == ''
    assert HOLISTIC.frame_problem({'right_hand': hand}) == ''
    assert HOLISTIC.frame_problem({}) == NOBODY
    assert HOLISTIC.frame_problem({'pose': np.zeros((33, 4))}) == 'degenerate pose'  # flagged present
    assert HOLISTIC.frame_problem({'pose': one_point(33)}) == 'degenerate pose'
    assert HOLISTIC.frame_problem({'pose': one_point(33), 'right_hand': hand}) == 'degenerate pose'
    assert HOLISTIC.frame_problem({'right_hand': hand}, ('pose',)) == 'missing pose'
    assert HOLISTIC.frame_problem({'right_hand': hand, 'pose': one_point(33)}, ('pose',)) == 'degenerate pose'
    # rows without flags (a CSV): an all-zero part is absent
    rows = np.stack([HOLISTIC.pack(d)[0] for d in ({'pose': a_part(33)}, {}, {'pose': one_point(33)})])
    assert HOLISTIC.frame_problems(rows).tolist() == ['', NOBODY, 'degenerate pose']
    assert HOLISTIC.frame_problems(rows, required_parts=('pose',)).tolist() == [
        '', 'missing pose', 'degenerate pose']


# --- recording -------------------------------------------------------------------

def read_rows(path):
    with open(path, newline='') as f:
        return list(csv.reader(f))[1:]


def test_the_writer_never_records_a_frame_without_a_person(tmp_path):
    path = str(tmp_path / 'p.csv')
    real = HOLISTIC.pack({'right_hand': a_part(21), 'pose': a_part(33, 1)})
    with dataset_writer.DatasetWriter(path, HOLISTIC, 'take') as w:
        assert w.write('GO', *real)
        assert not w.write('GO', *HOLISTIC.pack({}))                          # nobody, flagged absent
        assert not w.write('GO', [0.0] * HOLISTIC.n_values)                   # nobody, no flags
        assert not w.write('GO', *HOLISTIC.pack({'pose': np.zeros((33, 4))}))  # present but zero
        assert not w.write('GO', *HOLISTIC.pack({'pose': one_point(33)}))     # present, one point
        assert not w.write('GO', *HOLISTIC.pack({'pose': one_point(33), 'right_hand': a_part(21)}))
        assert w.write('STOP', *HOLISTIC.pack({'pose': a_part(33, 2)}))
    assert w.skipped == {dataset_writer.SKIP_NOBODY: 2, 'degenerate pose': 3}
    rows = read_rows(path)
    assert [r[0] for r in rows] == ['GO', 'STOP']
    assert json.load(open(str(tmp_path / 'p.json')))['classes'] == {'GO': 1, 'STOP': 1}


def test_required_parts_are_checked_for_being_a_detection_not_only_flagged(tmp_path):
    path = str(tmp_path / 'p.csv')
    with dataset_writer.DatasetWriter(path, HOLISTIC, 'take', required_parts=('pose',)) as w:
        assert not w.write('GO', *HOLISTIC.pack({'right_hand': a_part(21)}))
        assert not w.write('GO', *HOLISTIC.pack({'right_hand': a_part(21), 'pose': one_point(33)}))
        assert w.write('GO', *HOLISTIC.pack({'pose': a_part(33)}))
    assert w.skipped == {'missing pose': 1, 'degenerate pose': 1}


def test_record_says_how_many_frames_held_nobody(capsys):
    from sk_tracking.commands.record import print_summary
    print_summary({'csv': 'p.csv', 'rows_written': 3, 'source': 'v.mp4', 'frames_read': 10, 'unit': 'frames',
                   'project_classes': {'GO': 3}, 'classes': {'GO': 3},
                   'skipped': {NOBODY: 4, 'degenerate pose': 1, 'unlabelled': 2}}, False)
    out = capsys.readouterr().out
    assert 'nobody found 4' in out and '5 labelled frames without the person' in out


# --- training --------------------------------------------------------------------

def write_csv_with_nobody(folder, nobody_at=(0, 5), degenerate_at=(9,)):
    """A pose project of synthetic rows, some replaced by nobody (zeros) or one point."""
    X, y = synthetic.rows(POSE, per_class=10)
    X = X.copy()
    for i in nobody_at:
        X[i] = 0.0
    for i in degenerate_at:
        X[i] = one_point(33).ravel()
    path = str(folder / 'nb.csv')
    dataset_writer.save_dataset(path, X, y, POSE)
    return path, X, y


def test_training_refuses_rows_holding_nobody_naming_their_lines(tmp_path):
    path, _, _ = write_csv_with_nobody(tmp_path)
    with pytest.raises(TrainingError) as err:
        train_to_bundle(path, str(tmp_path), algorithms='lr', parts=('pose',))
    text = str(err.value)
    assert '3 of 30 rows hold nobody' in text
    assert 'line 2: nobody found (class GO)' in text and 'line 7: nobody found' in text
    assert 'line 11: degenerate pose' in text and '--drop-empty' in text
    assert '\n' not in text
    assert not os.path.exists(models_dir(str(tmp_path)))


def test_the_library_trainer_refuses_them_too():
    ds = synthetic.dataset(per_class=10)
    X = ds.X.copy()
    X[3] = 0.0
    with pytest.raises(TrainingError, match='row 3: nobody found'):
        train(ds._replace(X=X), algorithms='lr')


def test_drop_empty_leaves_them_out_and_says_how_many(tmp_path, capsys):
    path, _, _ = write_csv_with_nobody(tmp_path)
    assert cli.main(['train', '--csv', path, '--parts', 'pose', '--data-dir', str(tmp_path), '--algorithms', 'lr',
                     '--no-progress']) == 2
    err = capsys.readouterr().err
    assert 'line 2: nobody found' in err and 'Traceback' not in err
    assert cli.main(['train', '--csv', path, '--parts', 'pose', '--data-dir', str(tmp_path), '--algorithms', 'lr',
                     '--no-progress', '--drop-empty']) == 0
    out = capsys.readouterr().out
    assert 'dropped 3 rows in which nobody was found' in out
    bundle = load('nb', str(tmp_path))
    assert bundle.required_parts == ('pose',)
    assert bundle.metrics['n_train'] + bundle.metrics['n_test'] == 27


def test_nobody_rows_keeps_groups_in_step():
    ds = synthetic.dataset(per_class=4)
    X = ds.X.copy()
    X[[1, 6]] = 0.0
    groups = np.array(['a'] * 6 + ['b'] * 6, dtype=object)
    kept, dropped = nobody_rows(ds._replace(X=X, groups=groups), drop=True)
    assert dropped == 2 and len(kept.y) == len(kept.groups) == 10
    assert list(kept.groups).count('a') == 5


def test_required_parts_are_the_parts_of_every_row_or_else_the_layout():
    X = np.stack([HOLISTIC.pack({'right_hand': a_part(21), 'pose': a_part(33)})[0],
                  HOLISTIC.pack({'pose': a_part(33, 1)})[0]])
    assert required_parts(X, HOLISTIC) == ('pose',)
    X = np.stack([HOLISTIC.pack({'right_hand': a_part(21)})[0], HOLISTIC.pack({'pose': a_part(33, 1)})[0]])
    assert required_parts(X, HOLISTIC) == HOLISTIC.parts


# --- bundles ---------------------------------------------------------------------

@pytest.fixture(scope='module')
def pose_result():
    return train(synthetic.dataset(per_class=20), algorithms='lr')


def test_a_bundle_whose_metadata_names_no_required_part_requires_its_layout(tmp_path, pose_result):
    bundle = Bundle.from_training(pose_result)
    assert bundle.required_parts == ('pose',)
    assert Bundle(bundle.model, bundle.classes, POSE, 'normalised').required_parts == ('pose',)
    bundle.required_parts = ()  # as an old bundle trained on "nobody" rows recorded it
    path = bundle.save(os.path.join(models_dir(str(tmp_path)), 'old'))
    import zipfile
    with zipfile.ZipFile(path) as z:
        assert json.loads(z.read('meta.json'))['required_parts'] == []
    assert load('old', str(tmp_path)).required_parts == ('pose',)


# --- classification --------------------------------------------------------------

def frame(cls, seed=0):
    rng = np.random.default_rng(seed)
    row = synthetic.templates(POSE, ('GO', 'LEFT', 'STOP'))[cls] + rng.normal(0, 0.003, POSE.n_values)
    return POSE.unpack(row)


@pytest.mark.parametrize('landmarks, reason', [
    ({'pose': None}, NOBODY),
    ({'pose': np.zeros((33, 4))}, 'degenerate pose'),
    ({'pose': one_point(33)}, 'degenerate pose'),
    ({'pose': one_point(33, 0.0, 0.0) + [0, 0, 0, 0.5]}, 'degenerate pose'),
])
def test_the_detector_gives_no_class_to_a_frame_without_a_person(pose_result, landmarks, reason):
    # required_parts=() as an old bundle's metadata or an explicit parameter may say:
    # nobody still gets no class, whatever the model would answer.
    det = Detector(Bundle.from_training(pose_result), default_threshold=0.0, required_parts=())
    assert det.update(POSE, frame('GO')).name == 'GO'
    r = det.update(POSE, landmarks)
    assert (r.name, r.probability, r.action, r.top_name, r.reason) == ('', 0.0, '', '', reason)
    assert det.update(POSE, frame('GO')).name == 'GO'


def test_the_detector_ignores_a_nobody_part_the_model_does_not_read(pose_result):
    det = Detector(Bundle.from_training(pose_result), default_threshold=0.0)
    assert det.update(HOLISTIC, dict(frame('STOP'), right_hand=None, left_hand=None)).name == 'STOP'


def test_predict_gives_no_class_to_rows_holding_nobody(tmp_path, pose_result, capsys):
    Bundle.from_training(pose_result).save(os.path.join(models_dir(str(tmp_path)), 'm'))
    X, y = synthetic.rows(POSE, per_class=2)
    X = X.copy()
    X[0] = 0.0
    X[1] = one_point(33).ravel()
    path = str(tmp_path / 'rows.csv')
    dataset_writer.save_dataset(path, X, y, POSE)
    assert cli.main(['predict', '--model', 'm', '--data-dir', str(tmp_path), '--csv', path, '--json']) == 0
    rows = json.loads(capsys.readouterr().out)['predictions']
    assert [(r['name'], r['probability'], r.get('reason')) for r in rows[:2]] == [
        ('', 0.0, 'missing pose'), ('', 0.0, 'degenerate pose')]
    assert all(r['name'] == r['class'] for r in rows[2:])
    assert len(read_dataset(path, ('pose',)).y) == 6
