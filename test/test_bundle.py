"""Model bundles: round trip, checksum, allow-list, data-directory rule, layout check."""

import json
import os
import zipfile

import numpy as np
import pytest

import synthetic
from sk_tracking.bundle import (Bundle, BundleError, LayoutMismatchError, list_bundles, load,
                                models_dir, read_meta, resolve)
from sk_tracking.layout import Layout, LayoutError
from sk_tracking.training import train


@pytest.fixture(scope='module')
def result():
    return train(synthetic.dataset(), algorithms='lr,rc')


@pytest.fixture
def data_dir(tmp_path):
    return str(tmp_path / 'data')


def saved(result, data_dir, name='demo'):
    return Bundle.from_training(result, source='demo.csv').save(os.path.join(models_dir(data_dir), name))


def rewrite(path, **members):
    """Replaces members of the bundle zip at ``path``."""
    with zipfile.ZipFile(path) as z:
        contents = {n: z.read(n) for n in z.namelist()}
    contents.update(members)
    with zipfile.ZipFile(path, 'w') as z:
        for n, data in contents.items():
            z.writestr(n, data)


def test_round_trip_keeps_predictions_classes_layout_and_metrics(result, data_dir):
    path = saved(result, data_dir)
    assert path.endswith('demo.skbundle')
    bundle = load('demo', data_dir)
    X = synthetic.dataset(seed=0).X[:20]
    np.testing.assert_array_equal(bundle.model.predict(X), result.model.predict(X))
    assert bundle.classes == ['GO', 'LEFT', 'STOP']
    assert bundle.layout == Layout(('pose',))
    assert bundle.features == 'normalised'
    assert bundle.required_parts == ('pose',)
    assert bundle.metrics['algorithm'] == result.chosen
    assert bundle.metrics['accuracy'] == result.results[result.chosen].accuracy
    assert bundle.source == 'demo.csv'
    for lib in ('scikit-learn', 'numpy', 'skops', 'python'):
        assert bundle.versions[lib]
    assert len(bundle.sha256) == 64
    # the transform is inside the saved pipeline
    assert type(bundle.model.named_steps['features']).__name__ == 'NormalisedFeatures'


def test_save_is_atomic_and_leaves_no_temporary_files(result, data_dir, monkeypatch):
    path = saved(result, data_dir)
    saved(result, data_dir)  # overwrite in place
    assert sorted(os.listdir(models_dir(data_dir))) == ['demo.skbundle']
    with open(path, 'rb') as f:
        before = f.read()

    def fail(src, dst):
        raise OSError('disk full')
    monkeypatch.setattr(os, 'replace', fail)
    with pytest.raises(BundleError, match='disk full'):
        saved(result, data_dir)
    with open(path, 'rb') as f:
        assert f.read() == before  # the old bundle is untouched
    assert sorted(os.listdir(models_dir(data_dir))) == ['demo.skbundle']


def test_tampered_model_is_refused_by_its_checksum(result, data_dir):
    path = saved(result, data_dir)
    with zipfile.ZipFile(path) as z:
        model = bytearray(z.read('model.skops'))
    other = Bundle.from_training(train(synthetic.dataset(seed=5), algorithms='lr'))
    other_path = other.save(os.path.join(data_dir, 'other'))
    with zipfile.ZipFile(other_path) as z:
        swapped = z.read('model.skops')
    assert swapped != bytes(model)
    rewrite(path, **{'model.skops': swapped})
    with pytest.raises(BundleError, match='checksum .* does not match its metadata'):
        load('demo', data_dir)


def test_expected_checksum_catches_a_bundle_edited_with_its_metadata(result, data_dir):
    path = saved(result, data_dir)
    good = read_meta(path)['sha256']
    assert load('demo', data_dir, expected_sha256=good).sha256 == good
    with pytest.raises(BundleError, match='does not match the expected checksum'):
        load('demo', data_dir, expected_sha256='0' * 64)


def test_types_off_the_allow_list_are_refused(data_dir):
    import skops.io as sio
    from sklearn.pipeline import Pipeline
    from sklearn.preprocessing import FunctionTransformer
    from sklearn.linear_model import LogisticRegression
    ds = synthetic.dataset()
    evil = Pipeline([('f', FunctionTransformer(os.getcwd)), ('clf', LogisticRegression())])
    evil.named_steps['clf'].fit(ds.X, ds.y)
    evil.named_steps['f'].fit(ds.X)
    payload = sio.dumps(evil)
    path = saved(train(ds, algorithms='lr'), data_dir, 'evil')
    meta = read_meta(path)
    import hashlib
    meta['sha256'] = hashlib.sha256(payload).hexdigest()  # a consistent, forged bundle
    rewrite(path, **{'model.skops': payload, 'meta.json': json.dumps(meta)})
    with pytest.raises(BundleError, match='types outside the allow-list: .*getcwd'):
        load('evil', data_dir)


def test_bundle_outside_the_data_directory_is_refused_unless_allowed(result, tmp_path, data_dir):
    outside = Bundle.from_training(result).save(str(tmp_path / 'elsewhere' / 'm'))
    with pytest.raises(BundleError, match='outside the data directory'):
        load(outside, data_dir)
    with pytest.raises(BundleError, match='outside the data directory'):
        resolve('../elsewhere/m.skbundle', data_dir)
    assert load(outside, data_dir, allow_outside=True).classes == ['GO', 'LEFT', 'STOP']


def test_a_symlink_out_of_the_data_directory_is_refused(result, tmp_path, data_dir):
    outside = Bundle.from_training(result).save(str(tmp_path / 'elsewhere' / 'm'))
    os.makedirs(models_dir(data_dir))
    os.symlink(outside, os.path.join(models_dir(data_dir), 'link.skbundle'))
    with pytest.raises(BundleError, match='outside the data directory'):
        load('link', data_dir)


def test_layout_mismatch_is_refused_naming_both_layouts(result, data_dir):
    saved(result, data_dir)
    bundle = load('demo', data_dir)
    hands = Layout(('right_hand', 'left_hand'))
    with pytest.raises(LayoutMismatchError) as info:
        bundle.check_layout(hands)
    text = str(info.value)
    assert 'pose (33 landmarks, 132 values)' in text
    assert 'right_hand,left_hand (42 landmarks, 168 values)' in text
    assert isinstance(info.value, LayoutError)


def test_a_wider_layout_is_accepted_and_its_columns_selected(result, data_dir):
    saved(result, data_dir)
    bundle = load('demo', data_dir)
    wide = Layout(('right_hand', 'left_hand', 'pose'))
    index = bundle.column_index(wide)
    assert len(index) == 132 and index[0] == 168


def test_missing_or_foreign_files_are_refused(data_dir, tmp_path):
    with pytest.raises(BundleError, match='no such bundle'):
        load('nothing', data_dir)
    os.makedirs(models_dir(data_dir))
    with open(os.path.join(models_dir(data_dir), 'junk.skbundle'), 'w') as f:
        f.write('not a zip')
    with pytest.raises(BundleError, match='not a model bundle'):
        load('junk', data_dir)


def test_list_bundles_reads_metadata_only_newest_first(result, data_dir):
    saved(result, data_dir, 'first')
    b = Bundle.from_training(result)
    b.created = '2999-01-01T00:00:00Z'
    b.save(os.path.join(models_dir(data_dir), 'second'))
    listing = list_bundles(data_dir)
    assert [os.path.basename(p) for p, _ in listing] == ['second.skbundle', 'first.skbundle']
    assert listing[0][1]['classes'] == ['GO', 'LEFT', 'STOP']
    assert list_bundles(str(os.path.join(data_dir, 'none'))) == []
