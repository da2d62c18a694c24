"""Bundles saved by the flat layout (before the subpackages) still load and predict the same.

``test/data/old_layout`` holds three bundles written by sk_tracking at commit 362ecbe,
whose skops models name ``sk_tracking.features.*`` and ``sk_tracking.motion.MotionFeatures``,
and ``expected.json``: inputs and what those models predicted for them when they were saved.
"""

import json
import os
import shutil

import numpy as np
import pytest

from sk_tracking.learning import class_paths
from sk_tracking.learning.bundle import BundleError, load
from sk_tracking.learning.models_folder import models_dir
from sk_tracking.learning.features import NormalisedFeatures, RawFeatures
from sk_tracking.learning.motion_features import MotionFeatures

OLD = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data', 'old_layout')
NAMES = {'pose_normalised': NormalisedFeatures, 'pose_raw': RawFeatures, 'motion': MotionFeatures}


@pytest.fixture
def data_dir(tmp_path):
    folder = models_dir(str(tmp_path))
    os.makedirs(folder)
    for name in NAMES:
        shutil.copy(os.path.join(OLD, name + '.skbundle'), folder)
    return str(tmp_path)


@pytest.fixture(scope='module')
def expected():
    with open(os.path.join(OLD, 'expected.json')) as f:
        return json.load(f)


def test_the_fixtures_name_the_old_class_paths():
    import zipfile, io
    for name in NAMES:
        with zipfile.ZipFile(os.path.join(OLD, name + '.skbundle')) as bundle:
            model = bundle.read('model.skops')
        with zipfile.ZipFile(io.BytesIO(model)) as archive:
            schema = archive.read('schema.json').decode()
        assert ('"sk_tracking.motion"' if name == 'motion' else '"sk_tracking.features"') in schema


@pytest.mark.parametrize('name', sorted(NAMES))
def test_an_old_layout_bundle_loads_and_predicts_as_when_it_was_saved(data_dir, expected, name):
    bundle = load(name, data_dir)
    assert type(bundle.model.steps[0][1]) is NAMES[name]
    X = np.asarray(expected[name]['X'])
    assert bundle.model.predict(X).tolist() == expected[name]['predict']
    np.testing.assert_allclose(bundle.model.predict_proba(X), expected[name]['proba'], rtol=0, atol=1e-12)
    assert any('before the subpackage layout' in note for note in bundle.notes)


def test_without_the_migration_an_old_bundle_is_refused(data_dir, monkeypatch):
    monkeypatch.setattr(class_paths, 'MOVED', {})
    with pytest.raises(BundleError, match='sk_tracking.features.NormalisedFeatures'):
        load('pose_normalised', data_dir)


def test_a_bundle_saved_today_loads_without_a_migration_note(data_dir, expected, tmp_path):
    old = load('pose_raw', data_dir)
    from sk_tracking.learning.bundle import Bundle
    path = Bundle(model=old.model, classes=old.classes, layout=old.layout, features=old.features,
                  required_parts=old.required_parts, metrics=old.metrics).save(
        os.path.join(models_dir(data_dir), 'resaved'))
    again = load(path, data_dir)
    assert not any('subpackage' in note for note in again.notes)
    X = np.asarray(expected['pose_raw']['X'])
    assert again.model.predict(X).tolist() == expected['pose_raw']['predict']


def test_migration_leaves_other_models_byte_for_byte(data_dir):
    import zipfile
    path = os.path.join(models_dir(data_dir), 'resaved_check')
    old = load('pose_raw', data_dir)
    from sk_tracking.learning.bundle import Bundle
    saved = Bundle(model=old.model, classes=old.classes, layout=old.layout, features=old.features,
                   required_parts=old.required_parts).save(path)
    with zipfile.ZipFile(saved) as bundle:
        model = bundle.read('model.skops')
    assert class_paths.migrate(model) == (model, [])
