"""Feature transformers: scikit-learn conventions and the normalisation itself."""

import numpy as np
import pytest
from sklearn.base import clone
from sklearn.exceptions import NotFittedError

from sk_tracking.learning.features import FEATURES, NormalisedFeatures, RawFeatures, make_features
from sk_tracking.perception.landmarks import Hand, Pose
from sk_tracking.perception.layout import Layout, LayoutError

LAYOUT = Layout(('right_hand', 'left_hand', 'pose'))


def person(rng, centre=(0.5, 0.5), size=0.3):
    """A plausible random person: pose points around ``centre``, both hands present."""
    landmarks = {}
    pose = np.zeros((33, 4))
    pose[:, :2] = np.asarray(centre) + rng.uniform(-size, size, (33, 2))
    pose[:, 2] = rng.uniform(-0.2, 0.2, 33)
    pose[:, 3] = 0.9
    landmarks['pose'] = pose
    for part in ('right_hand', 'left_hand'):
        hand = np.zeros((21, 4))
        hand[:, :2] = np.asarray(centre) + rng.uniform(-size / 4, size / 4, (21, 2))
        hand[:, 2] = rng.uniform(-0.05, 0.05, 21)
        landmarks[part] = hand
    return landmarks


def moved(landmarks, scale, offset):
    """Every part scaled by ``scale`` about the origin and shifted by ``offset`` (x, y)."""
    out = {}
    for part, arr in landmarks.items():
        if arr is None:
            out[part] = None
            continue
        arr = arr.copy()
        arr[:, :3] *= scale
        arr[:, :2] += offset
        out[part] = arr
    return out


def test_fit_returns_self_and_sets_trailing_underscore_attributes():
    X = np.vstack([LAYOUT.pack(person(np.random.default_rng(i)))[0] for i in range(3)])
    for cls in (RawFeatures, NormalisedFeatures):
        t = cls(parts=LAYOUT.parts)
        assert t.fit(X) is t
        assert t.layout_parts_ == LAYOUT.parts
        assert t.n_features_in_ == LAYOUT.n_values


def test_init_only_stores_settings_so_clone_and_get_params_work():
    t = NormalisedFeatures(parts=('pose',), min_hip_visibility=0.5)
    assert t.get_params() == {'parts': ('pose',), 'min_hip_visibility': 0.5}
    assert not hasattr(t, 'layout_parts_')
    assert clone(t).get_params() == t.get_params()


def test_transform_before_fit_raises_not_fitted():
    with pytest.raises(NotFittedError):
        NormalisedFeatures(parts=('pose',)).transform(np.zeros((1, 132)))


def test_width_that_does_not_fit_the_parts_is_refused():
    with pytest.raises(LayoutError, match='do not fit parts pose'):
        NormalisedFeatures(parts=('pose',)).fit(np.zeros((2, 84)))
    t = RawFeatures().fit(np.zeros((2, 132)))  # inferred: pose
    assert t.layout_parts_ == ('pose',)
    with pytest.raises(LayoutError, match='fitted on 132 values'):
        t.transform(np.zeros((1, 168)))


def test_normalised_features_do_not_change_when_the_person_moves_and_shrinks():
    rng = np.random.default_rng(7)
    rows = [person(rng) for _ in range(5)]
    X = np.vstack([LAYOUT.pack(lm)[0] for lm in rows])
    X_moved = np.vstack([LAYOUT.pack(moved(lm, 0.6, (0.25, -0.1)))[0] for lm in rows])
    norm = NormalisedFeatures(parts=LAYOUT.parts).fit(X)
    raw = RawFeatures(parts=LAYOUT.parts).fit(X)
    np.testing.assert_allclose(norm.transform(X), norm.transform(X_moved), atol=1e-9)
    assert np.abs(raw.transform(X) - raw.transform(X_moved)).max() > 0.1


def test_hand_is_relative_to_its_wrist_and_scaled_by_the_palm():
    lm = person(np.random.default_rng(3))
    out = NormalisedFeatures(parts=LAYOUT.parts).fit_transform(LAYOUT.pack(lm)[0][None])[0]
    hand = out[LAYOUT.slice_of('right_hand')].reshape(21, 4)
    np.testing.assert_allclose(hand[Hand.WRIST, :3], 0.0)
    assert np.linalg.norm(hand[Hand.MIDDLE_FINGER_MCP, :2]) == pytest.approx(1.0)


def test_pose_is_relative_to_shoulder_and_hip_centres_and_scaled_by_the_torso():
    lm = person(np.random.default_rng(4))
    out = NormalisedFeatures(parts=LAYOUT.parts).fit_transform(LAYOUT.pack(lm)[0][None])[0]
    pose = out[LAYOUT.slice_of('pose')].reshape(33, 4)
    shoulders = (pose[Pose.LEFT_SHOULDER, :2] + pose[Pose.RIGHT_SHOULDER, :2]) / 2
    hips = (pose[Pose.LEFT_HIP, :2] + pose[Pose.RIGHT_HIP, :2]) / 2
    np.testing.assert_allclose((shoulders + hips) / 2, 0.0, atol=1e-12)
    assert np.linalg.norm(shoulders - hips) == pytest.approx(1.0)
    np.testing.assert_allclose(pose[:, 3], 0.9)  # visibility passes unchanged


def test_pose_without_visible_hips_is_scaled_by_the_shoulder_width():
    lm = person(np.random.default_rng(5))
    lm['pose'][[Pose.LEFT_HIP, Pose.RIGHT_HIP], 3] = 0.05
    out = NormalisedFeatures(parts=('pose',)).fit_transform(Layout(('pose',)).pack(lm)[0][None])[0]
    pose = out.reshape(33, 4)
    np.testing.assert_allclose((pose[Pose.LEFT_SHOULDER, :2] + pose[Pose.RIGHT_SHOULDER, :2]) / 2, 0.0,
                               atol=1e-12)
    assert np.linalg.norm(pose[Pose.LEFT_SHOULDER, :2] - pose[Pose.RIGHT_SHOULDER, :2]) == pytest.approx(1.0)


def test_absent_part_stays_all_zero():
    lm = person(np.random.default_rng(6))
    lm['left_hand'] = None
    out = NormalisedFeatures(parts=LAYOUT.parts).fit_transform(LAYOUT.pack(lm)[0][None])[0]
    assert not out[LAYOUT.slice_of('left_hand')].any()
    assert out[LAYOUT.slice_of('right_hand')].any()


def test_make_features_knows_every_kind_and_refuses_others():
    # The registry is complete at import: nothing adds kinds at run time.
    assert set(FEATURES) == {'raw', 'normalised', 'motion'}
    assert isinstance(make_features('raw', ('pose',)), RawFeatures)
    with pytest.raises(ValueError, match='unknown features'):
        make_features('polar', ('pose',))


def test_training_lists_the_same_feature_kinds():
    from sk_tracking.learning.algorithms import FEATURE_KINDS
    # The trainer's options are the landmark kinds ('motion' reads windows of frames and
    # is trained by train-motion).
    assert set(FEATURE_KINDS) <= set(FEATURES)
    assert set(FEATURE_KINDS) == {'raw', 'normalised'}
