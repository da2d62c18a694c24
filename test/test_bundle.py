"""Model bundles: round trip, checksum, allow-list, data-directory rule, layout check."""

import hashlib
import json
import os
import zipfile

import numpy as np
import pytest
import synthetic

from sk_tracking.learning import bundle_format
from sk_tracking.learning.bundle import Bundle, BundleError, LayoutMismatchError, load, version_warnings
from sk_tracking.learning.models_folder import list_bundles, models_dir, resolve
from sk_tracking.learning.bundle_format import read_meta
from sk_tracking.learning.training import train
from sk_tracking.perception.layout import Layout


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


def members_of(path):
    with zipfile.ZipFile(path) as z:
        return {n: z.read(n) for n in z.namelist()}


def forge(path, **members):
    """Replaces members and recomputes SHA256SUMS: a consistent bundle with other contents."""
    contents = members_of(path)
    contents.update(members)
    contents['SHA256SUMS'] = ''.join('%s  %s\n' % (hashlib.sha256(contents[n]).hexdigest(), n)
                                     for n in ('meta.json', 'model.skops')).encode()
    rewrite(path, **contents)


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
    assert bundle.format == 2 and bundle.notes == []
    # the checksum the user compares against covers metadata and model
    sums = members_of(path)['SHA256SUMS']
    assert bundle.sha256 == hashlib.sha256(sums).hexdigest()
    assert set(sums.decode().split()) >= {'meta.json', 'model.skops'}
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
    good = load('demo', data_dir).sha256
    assert load('demo', data_dir, expected_sha256=good).sha256 == good
    with pytest.raises(BundleError, match='does not match the expected checksum'):
        load('demo', data_dir, expected_sha256='0' * 64)
    # metadata edited and every checksum inside the file recomputed: the recorded one differs
    meta = read_meta(path)
    meta['source'] = 'somewhere else'
    forge(path, **{'meta.json': json.dumps(meta).encode()})
    assert load('demo', data_dir).source == 'somewhere else'
    with pytest.raises(BundleError, match='does not match the expected checksum'):
        load('demo', data_dir, expected_sha256=good)


def test_edited_metadata_is_refused_by_the_checksum(result, data_dir):
    path = saved(result, data_dir)
    meta = read_meta(path)
    meta['parts'] = ['right_hand']
    meta['n_values'] = 84
    rewrite(path, **{'meta.json': json.dumps(meta).encode()})
    with pytest.raises(BundleError, match='meta.json checksum .* does not match its metadata checksums'):
        load('demo', data_dir)
    with pytest.raises(BundleError, match='meta.json checksum'):
        read_meta(path)


def test_metadata_at_odds_with_the_model_is_refused_even_with_consistent_checksums(result, data_dir):
    path = saved(result, data_dir)
    meta = read_meta(path)
    meta['parts'], meta['n_values'], meta['required_parts'] = ['right_hand'], 84, []
    forge(path, **{'meta.json': json.dumps(meta).encode()})
    with pytest.raises(BundleError, match='metadata says parts right_hand but the model was fitted on pose'):
        load('demo', data_dir)
    meta = read_meta(saved(result, data_dir))
    meta['features'] = 'raw'
    forge(path, **{'meta.json': json.dumps(meta).encode()})
    with pytest.raises(BundleError, match="metadata says features 'raw' but the model's feature step is "
                                          "NormalisedFeatures"):
        load('demo', data_dir)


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
    forge(path, **{'model.skops': payload})  # a consistent, forged bundle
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
    assert isinstance(info.value, BundleError)  # a model that cannot be used here (one family: test_errors)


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
    with open(os.path.join(models_dir(data_dir), 'junk.skbundle'), 'w') as f:
        f.write('not a zip')
    listing = list_bundles(data_dir)
    assert [os.path.basename(e.path) for e in listing] == ['second.skbundle', 'first.skbundle', 'junk.skbundle']
    assert listing[0].meta['classes'] == ['GO', 'LEFT', 'STOP']
    assert listing[0].sha256 == load('second', data_dir).sha256 and not listing[0].error
    assert listing[2].meta is None and listing[2].error.startswith('not a model bundle')
    assert list_bundles(str(os.path.join(data_dir, 'none'))) == []


# --- the metadata schema ---

def _set(**changes):
    def mutate(meta):
        meta.update(changes)
        return meta
    return mutate


def _drop(key):
    def mutate(meta):
        del meta[key]
        return meta
    return mutate


SCHEMA_CASES = [
    ('a list', lambda meta: [meta], 'meta.json must be a JSON object, got list'),
    ('parts 5', _set(parts=5), 'parts must be a list of non-empty strings, got 5'),
    ('parts unknown', _set(parts=['elbow']), "parts unknown part 'elbow'"),
    ('parts twice', _set(parts=['pose', 'pose']), 'parts lists a name twice'),
    ('classes null', _set(classes=None), 'classes must be a list of non-empty strings, got None'),
    ('classes empty', _set(classes=[]), 'classes must not be empty'),
    ('classes numbers', _set(classes=[1, 2, 3]), 'classes must be a list of non-empty strings'),
    ('no classes', _drop('classes'), 'classes must be a list'),
    ('n_values', _set(n_values=84), 'n_values must be 132 for parts pose, got 84'),
    ('n_values text', _set(n_values='132'), 'n_values must be 132'),
    ('features', _set(features=5), 'features must be a feature kind name, got 5'),
    ('required_parts', _set(required_parts=['right_hand']), 'required_parts names right_hand, which parts pose lacks'),
    ('required_parts text', _set(required_parts='pose'), 'required_parts must be a list'),
    ('metrics', _set(metrics=[1]), 'metrics must be an object'),
    ('accuracy', _set(metrics={'accuracy': 'high'}), 'metrics.accuracy must be a number'),
    ('algorithm', _set(metrics={'algorithm': ['lr']}), 'metrics.algorithm must be a string'),
    ('settings', _set(metrics={'settings': 3}), 'metrics.settings must be an object'),
    ('motion window', _set(metrics={'settings': {'motion': {'window_s': 'x', 'n_frames': 30}}}),
     'metrics.settings.motion.window_s must be a number > 0'),
    ('motion frames', _set(metrics={'settings': {'motion': {'window_s': 1.5, 'n_frames': 2}}}),
     'metrics.settings.motion.n_frames must be a whole number >= 4'),
    ('versions', _set(versions=['1.0']), 'versions must be an object of version strings'),
    ('created', _set(created=2026), 'created must be a string'),
    ('format 3', _set(format=3), 'bundle format 3, this version reads 1 and 2'),
    ('format text', _set(format='2'), "bundle format '2', this version reads"),
]


@pytest.mark.parametrize('mutate,message', [c[1:] for c in SCHEMA_CASES], ids=[c[0] for c in SCHEMA_CASES])
def test_metadata_off_the_schema_is_refused_naming_the_field(result, data_dir, mutate, message):
    path = saved(result, data_dir)
    forge(path, **{'meta.json': json.dumps(mutate(read_meta(path))).encode()})
    with pytest.raises(BundleError) as info:
        load('demo', data_dir)
    assert message in str(info.value)
    assert '\n' not in str(info.value)
    listing = list_bundles(data_dir)
    assert listing[0].meta is None and message in listing[0].error


def test_metadata_that_is_not_json_is_refused(result, data_dir):
    path = saved(result, data_dir)
    for payload in (b'{"format": 2,', b'\xff\xfe', b'[' * 100000):
        forge(path, **{'meta.json': payload})
        with pytest.raises(BundleError, match='meta.json is not valid JSON'):
            load('demo', data_dir)


# --- sizes ---

def test_a_member_over_its_size_limit_is_refused_before_it_is_read(result, data_dir, monkeypatch):
    path = saved(result, data_dir)
    meta = read_meta(path)
    meta['source'] = ' ' * (bundle_format.MAX_META_BYTES + 10)
    forge(path, **{'meta.json': json.dumps(meta).encode()})
    read = []
    real_read = zipfile.ZipFile.read
    monkeypatch.setattr(zipfile.ZipFile, 'read', lambda self, name, *a: read.append(name) or real_read(self, name, *a))
    with pytest.raises(BundleError, match=r'meta.json declares \d+ bytes, more than the 1048576'):
        load('demo', data_dir)
    assert read == []  # refused on the declared size, nothing inflated
    listing = list_bundles(data_dir)
    assert 'more than the 1048576' in listing[0].error


def test_a_member_lying_about_its_size_is_refused(result, data_dir):
    import struct
    path = saved(result, data_dir)
    contents = members_of(path)
    with zipfile.ZipFile(path, 'w', zipfile.ZIP_DEFLATED) as z:
        z.writestr('meta.json', b' ' * 5000000)  # first member; inflates to 5 MB
        z.writestr('model.skops', contents['model.skops'])
    with zipfile.ZipFile(path) as z:
        central = z.start_dir
    data = bytearray(open(path, 'rb').read())
    # Declare 100 bytes for meta.json in its local header and its central directory entry.
    assert data[30:39] == b'meta.json' and data[central + 46:central + 55] == b'meta.json'
    struct.pack_into('<I', data, 22, 100)
    struct.pack_into('<I', data, central + 24, 100)
    open(path, 'wb').write(bytes(data))
    with pytest.raises(BundleError, match='not a model bundle .*CRC'):
        load('demo', data_dir)


def test_a_model_that_would_unpack_beyond_the_limit_is_refused(result, data_dir, monkeypatch):
    from sk_tracking.learning import bundle as bundles
    saved(result, data_dir)
    monkeypatch.setattr(bundles, 'MAX_MODEL_BYTES', 1000)
    with pytest.raises(BundleError, match='the model would unpack to \\d+ bytes, more than the 1000 allowed'):
        load('demo', data_dir)


def test_unexpected_or_repeated_members_are_refused(result, data_dir):
    path = saved(result, data_dir)
    rewrite(path, **{'run_me.py': b'print(1)'})
    with pytest.raises(BundleError, match='unexpected member run_me.py'):
        load('demo', data_dir)
    path = saved(result, data_dir)
    with zipfile.ZipFile(path, 'a') as z, pytest.warns(UserWarning, match='Duplicate name'):
        z.writestr('meta.json', b'{}')
    with pytest.raises(BundleError, match='a member appears twice'):
        load('demo', data_dir)


# --- bundles of format 1 (before the checksum covered the metadata) ---

def legacy(result, data_dir, name='old', **meta_changes):
    """A format-1 bundle as the previous version wrote it: meta.json holds the model's SHA-256."""
    import skops.io as sio
    b = Bundle.from_training(result, source='demo.csv')
    model = sio.dumps(b.model)
    meta = dict(b.meta(), format=1, sha256=hashlib.sha256(model).hexdigest())
    meta.update(meta_changes)
    meta = {k: v for k, v in meta.items() if v is not None}
    path = os.path.join(models_dir(data_dir), name + '.skbundle')
    os.makedirs(models_dir(data_dir), exist_ok=True)
    with zipfile.ZipFile(path, 'w', zipfile.ZIP_DEFLATED) as z:
        z.writestr('meta.json', json.dumps(meta))
        z.writestr('model.skops', model)
    return path


def test_a_format_1_bundle_loads_with_a_note_to_retrain(result, data_dir):
    path = legacy(result, data_dir)
    bundle = load('old', data_dir)
    assert bundle.format == 1 and bundle.classes == ['GO', 'LEFT', 'STOP']
    X = synthetic.dataset(seed=0).X[:10]
    np.testing.assert_array_equal(bundle.model.predict(X), result.model.predict(X))
    assert bundle.sha256 == read_meta(path)['sha256']  # what a user recorded for it before
    assert load('old', data_dir, expected_sha256=bundle.sha256).format == 1
    notes = version_warnings(bundle)
    assert any('bundle format 1' in n and 'retrain' in n for n in notes)
    assert list_bundles(data_dir)[0].notes == bundle.notes


def test_a_format_1_bundle_without_a_model_checksum_is_refused(result, data_dir):
    legacy(result, data_dir, sha256=None)
    with pytest.raises(BundleError, match='format 1 bundle without a model checksum .* retrain it'):
        load('old', data_dir)
    legacy(result, data_dir, sha256='')
    with pytest.raises(BundleError, match='format 1 bundle without a model checksum'):
        load('old', data_dir)


def test_a_format_1_bundle_with_a_swapped_model_or_edited_parts_is_refused(result, data_dir):
    import skops.io as sio
    other = train(synthetic.dataset(seed=5), algorithms='lr').model
    path = legacy(result, data_dir)
    rewrite(path, **{'model.skops': sio.dumps(other)})
    with pytest.raises(BundleError, match='model checksum .* does not match its metadata'):
        load('old', data_dir)
    legacy(result, data_dir, parts=['right_hand'], n_values=84, required_parts=[])
    with pytest.raises(BundleError, match='metadata says parts right_hand but the model was fitted on pose'):
        load('old', data_dir)


def test_a_bundle_without_sha256sums_claiming_format_2_is_refused(result, data_dir):
    path = saved(result, data_dir)
    contents = members_of(path)
    del contents['SHA256SUMS']
    os.unlink(path)
    rewrite_path = path
    with zipfile.ZipFile(rewrite_path, 'w') as z:
        for n, data in contents.items():
            z.writestr(n, data)
    with pytest.raises(BundleError, match='format 2 bundle without SHA256SUMS'):
        load('demo', data_dir)


# --- where bundles are written ---

def test_saving_outside_the_data_directory_is_refused_unless_allowed(result, tmp_path, data_dir):
    b = Bundle.from_training(result)
    with pytest.raises(BundleError, match='outside the data directory'):
        b.save(str(tmp_path / 'elsewhere' / 'm'), data_dir)
    assert not os.path.exists(str(tmp_path / 'elsewhere'))
    with pytest.raises(BundleError, match='outside the data directory'):
        b.save('../escape', data_dir)
    assert b.save('models/inside', data_dir) == os.path.join(models_dir(data_dir), 'inside.skbundle')
    assert b.save(str(tmp_path / 'elsewhere' / 'm'), data_dir, allow_outside=True).endswith('m.skbundle')


def test_save_refuses_what_load_would_refuse_and_writes_nothing(result, data_dir, monkeypatch):
    b = Bundle.from_training(result)
    b.features = None
    with pytest.raises(BundleError, match='bad metadata: features must be a feature kind name'):
        b.save('models/bad', data_dir)
    b = Bundle.from_training(result)
    monkeypatch.setitem(bundle_format.MEMBER_LIMITS, 'model.skops', 100)
    with pytest.raises(BundleError, match=r'its model.skops would hold \d+ bytes, more than the 100'):
        b.save('models/big', data_dir)
    assert not os.path.exists(models_dir(data_dir)) or os.listdir(models_dir(data_dir)) == []


def test_a_bad_metadata_value_is_quoted_as_every_other_message_quotes_it():
    # bundle_format quotes values with core.config_files.brief, not a shorter copy of its own.
    from sk_tracking.core.config_files import brief
    value = 'x' * 500
    with pytest.raises(BundleError) as err:
        bundle_format.validate_meta({'format': value}, 'b.skbundle')
    assert brief(value) in str(err.value)
