"""Training: datasets, splits, the four pipelines, the best-by-score choice and reports."""

import collections
import json
import os

import matplotlib
import numpy as np
import pytest
import synthetic

from sk_tracking.data.dataset import read_dataset
from sk_tracking.data.project import DatasetError
from sk_tracking.learning.algorithms import (ALGORITHMS, make_pipeline, parse_algorithms, register_algorithm,
                                             TrainingError)
from sk_tracking.learning.pose_augmentation import augment
from sk_tracking.learning.splits import split_dataset
from sk_tracking.learning.trainer import save_confusion_png
from sk_tracking.learning.training import train
from sk_tracking.perception.layout import Layout

FAST = {'rf': {'n_estimators': 10}, 'gb': {'n_estimators': 10}}


def test_four_pipelines_of_the_report_are_standard_scaler_then_the_classifier():
    assert list(ALGORITHMS)[:4] == ['lr', 'rc', 'rf', 'gb']
    names = {'lr': 'LogisticRegression', 'rc': 'RidgeClassifier', 'rf': 'RandomForestClassifier',
             'gb': 'GradientBoostingClassifier'}
    for algo, cls in names.items():
        pipe = make_pipeline(algo, synthetic.POSE)
        assert [name for name, _ in pipe.steps] == ['features', 'scale', 'clf']
        assert type(pipe.named_steps['scale']).__name__ == 'StandardScaler'
        assert type(pipe.named_steps['clf']).__name__ == cls


def test_training_on_separable_data_scores_every_algorithm_and_picks_the_best():
    result = train(synthetic.dataset(), params=FAST)
    assert list(result.results) == ['lr', 'rc', 'rf', 'gb']
    for r in result.results.values():
        assert r.accuracy >= 0.9
        assert set(r.precision) == set(r.recall) == {'GO', 'LEFT', 'STOP'}
        assert r.confusion.sum() == result.n_test
    best = max(r.accuracy for r in result.results.values())
    assert result.results[result.chosen].accuracy == best
    assert result.n_train + result.n_test == 90
    assert result.n_test == 27  # the report's 30%


def test_best_is_chosen_by_score_not_always_the_random_forest():
    # A one-tree, depth-1 forest cannot tell three classes apart; the linear model can.
    ds = synthetic.dataset(per_class=20)
    result = train(ds, algorithms='rf,lr', params={'rf': {'n_estimators': 1, 'max_depth': 1}})
    assert result.results['lr'].accuracy > result.results['rf'].accuracy
    assert result.chosen == 'lr'


def test_report_json_has_exactly_the_issue_structure():
    result = train(synthetic.dataset(), algorithms='lr,rc,rf,gb', params=FAST)
    doc = json.loads(json.dumps(result.report()))
    assert list(doc) == ['algorithms', 'chosen', 'classes', 'n_train', 'n_test', 'selection']
    assert list(doc['algorithms']) == ['lr', 'rc', 'rf', 'gb']
    assert all(isinstance(doc['algorithms'][a]['accuracy'], float) for a in doc['algorithms'])
    assert doc['chosen'] in doc['algorithms']
    assert doc['classes'] == ['GO', 'LEFT', 'STOP']
    assert (doc['n_train'], doc['n_test']) == (63, 27)


def test_split_is_stratified_and_seeded_by_1234():
    ds = synthetic.dataset(per_class=20)
    split = split_dataset(ds)
    assert split.kind == 'stratified'
    counts = collections.Counter(ds.y[split.test])
    assert sorted(counts.values()) == [6, 6, 6]
    assert np.array_equal(split.test, split_dataset(ds).test)
    assert not np.array_equal(split.test, split_dataset(ds, random_state=1).test)


def test_grouped_split_keeps_every_source_on_one_side(tmp_path):
    ds = read_dataset(synthetic.write_project(str(tmp_path), n_sources=5))
    split = split_dataset(ds)
    assert split.kind == 'grouped'
    assert not set(ds.groups[split.train]) & set(ds.groups[split.test])
    result = train(ds, algorithms='lr')
    assert result.split.kind == 'grouped'
    assert result.metrics()['split'] == 'grouped'


def test_grouped_split_falls_back_to_stratified_without_sources_and_refuses_when_forced(tmp_path):
    ds = read_dataset(synthetic.write_project(str(tmp_path)))
    assert split_dataset(ds).kind == 'stratified'
    with pytest.raises(TrainingError, match='cannot split by source'):
        split_dataset(ds, mode='grouped')


def test_cross_validation_gives_per_fold_scores_and_drives_the_choice():
    # The algorithms must really differ, or any choice passes: a one-stump forest cannot
    # tell three classes apart, the linear model can; the forest is listed first, so
    # "always the first" fails here.
    result = train(synthetic.dataset(per_class=20), algorithms='rf,lr', cv_folds=3,
                   params={'rf': {'n_estimators': 1, 'max_depth': 1}})
    for r in result.results.values():
        assert len(r.cv_accuracy) == 3
    means = {n: np.mean(r.cv_accuracy) for n, r in result.results.items()}
    assert means['lr'] > means['rf'] + 0.2
    assert result.chosen == 'lr'
    assert 'cv_accuracy' in result.report()['algorithms']['lr']
    with pytest.raises(TrainingError, match='at least 2 folds'):
        train(synthetic.dataset(), algorithms='lr', cv_folds=1)


def test_load_dataset_with_metadata_takes_parts_and_sources(tmp_path):
    path = synthetic.write_project(str(tmp_path), n_sources=3)
    ds = read_dataset(path)
    assert ds.layout == Layout(('pose',))
    assert ds.X.shape == (90, 132)
    assert sorted(set(ds.groups)) == ['take0.mp4', 'take1.mp4', 'take2.mp4']
    assert ds.metadata['project'] == 'demo'


def test_bare_csv_infers_parts_from_width_or_takes_them_given(tmp_path):
    hand = Layout(('right_hand',))
    path = synthetic.write_project(str(tmp_path), layout=hand, with_metadata=False)
    with pytest.raises(DatasetError, match='84 values fit several layouts'):
        read_dataset(path)
    assert read_dataset(path, parts=('left_hand',)).layout == Layout(('left_hand',))
    pose_path = synthetic.write_project(str(tmp_path), name='bare', with_metadata=False)
    ds = read_dataset(pose_path)
    assert ds.layout == Layout(('pose',)) and ds.groups is None and ds.metadata == {}


def test_bad_csv_files_are_refused_with_a_reason(tmp_path):
    path = str(tmp_path / 'x.csv')
    with open(path, 'w') as f:
        f.write('label,x1\nGO,0.1\n')
    with pytest.raises(DatasetError, match='first column must be "class"'):
        read_dataset(path)
    with pytest.raises(DatasetError, match='no such file'):
        read_dataset(str(tmp_path / 'missing.csv'))
    good = synthetic.write_project(str(tmp_path), name='meta')
    with pytest.raises(DatasetError, match='disagree with the metadata'):
        read_dataset(good, parts=('right_hand', 'left_hand', 'pose'))


def test_sources_beyond_the_rows_are_refused(tmp_path):
    path = synthetic.write_project(str(tmp_path), n_sources=3)
    meta_path = path[:-4] + '.json'
    with open(meta_path) as f:
        meta = json.load(f)
    meta['sources'][-1]['n_rows'] += 5
    with open(meta_path, 'w') as f:
        json.dump(meta, f)
    with pytest.raises(DatasetError, match='sources cover 95 rows, the file has 90'):
        read_dataset(path)


def test_one_class_cannot_train():
    ds = synthetic.dataset(classes=('GO',))
    with pytest.raises(TrainingError, match='at least two classes'):
        train(ds, algorithms='lr')


def test_confusion_matrix_png_is_written_without_touching_the_pyplot_backend(tmp_path):
    backend = matplotlib.get_backend()
    result = train(synthetic.dataset(), algorithms='lr')
    path = save_confusion_png(result, str(tmp_path / 'cm.png'))
    with open(path, 'rb') as f:
        assert f.read(8) == b'\x89PNG\r\n\x1a\n'
    assert os.path.getsize(path) > 2000
    assert matplotlib.get_backend() == backend


def test_algorithms_are_extensible_by_registration():
    from sklearn.neighbors import KNeighborsClassifier
    register_algorithm('knn', lambda random_state, **p: KNeighborsClassifier(**p), 'KNeighbors')
    try:
        assert parse_algorithms('lr,knn') == ('lr', 'knn')
        result = train(synthetic.dataset(), algorithms='knn', params={'knn': {'n_neighbors': 3}})
        assert result.chosen == 'knn'
    finally:
        ALGORITHMS.pop('knn')
    with pytest.raises(TrainingError, match='unknown algorithm knn'):
        parse_algorithms('knn')


def test_progress_bar_is_shown_on_stderr_when_asked(capsys):
    train(synthetic.dataset(), algorithms='lr,rc', progress=True)
    assert 'training' in capsys.readouterr().err
    train(synthetic.dataset(), algorithms='lr,rc', progress=False)
    assert capsys.readouterr().err == ''


def test_augment_moves_present_parts_and_keeps_absent_ones_zero():
    layout = Layout(('right_hand', 'pose'))
    row = np.zeros(layout.n_values)
    row[layout.slice_of('pose')] = np.tile([0.5, 0.5, 0.0, 0.9], 33)
    copies = augment(row[None], layout, 8, np.random.default_rng(0))
    assert copies.shape == (8, layout.n_values)
    assert not copies[:, layout.slice_of('right_hand')].any()
    pose = copies[:, layout.slice_of('pose')].reshape(8, 33, 4)
    assert np.ptp(pose[:, :, 0].mean(axis=1)) > 0.01  # shifted by different amounts
    np.testing.assert_allclose(pose[:, :, 3], 0.9)
