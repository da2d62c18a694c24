"""Detector logic: probabilities, per-class thresholds, smoothing, missing parts, actions."""

import numpy as np
import scipy.special
import pytest
import synthetic

from sk_tracking.core.actions import ActionMap
from sk_tracking.core.params import ParameterError
from sk_tracking.learning.bundle import Bundle, LayoutMismatchError
from sk_tracking.learning.detector import Detector, FrameResult
from sk_tracking.learning.detector_config import build_detector, detector_config
from sk_tracking.learning.probabilities import class_probabilities, top_classes
from sk_tracking.learning.smoothing import Smoother
from sk_tracking.learning.thresholds import parse_thresholds
from sk_tracking.learning.training import train
from sk_tracking.perception.drawing import draw_overlay, overlay_anchor, overlay_lines
from sk_tracking.perception.landmarks import Pose
from sk_tracking.perception.layout import Layout

POSE = synthetic.POSE


@pytest.fixture(scope='module')
def bundles():
    ds = synthetic.dataset(per_class=20)
    result = train(ds, algorithms='lr,rc')
    out = {}
    for name in ('lr', 'rc'):
        result.chosen = name
        out[name] = Bundle.from_training(result)
    return out


def frame(cls, seed=0):
    """Landmarks of one frame of ``cls`` (its template plus a little noise)."""
    rng = np.random.default_rng(seed)
    row = synthetic.templates(POSE, ('GO', 'LEFT', 'STOP'))[cls] + rng.normal(0, 0.003, POSE.n_values)
    return POSE.unpack(row)


class ScaledModel:
    """Wraps a model and squashes its probabilities towards uniform by ``alpha``."""

    def __init__(self, model, alpha):
        self.model, self.alpha, self.classes_ = model, alpha, model.classes_

    def predict_proba(self, X):
        p = self.model.predict_proba(X)
        return self.alpha * p + (1 - self.alpha) / p.shape[1]


def test_ridge_classifier_gets_a_softmax_of_its_decision_function(bundles):
    model = bundles['rc'].model
    assert not hasattr(model, 'predict_proba')
    X = synthetic.dataset(per_class=3).X
    probs = class_probabilities(model, X)
    np.testing.assert_allclose(probs, scipy.special.softmax(model.decision_function(X), axis=1))
    np.testing.assert_allclose(probs.sum(axis=1), 1.0)
    names, top = top_classes(model, X)
    assert list(names) == list(model.predict(X))
    assert (top > 0.5).all()


def test_binary_decision_function_becomes_a_logistic():
    from sklearn.linear_model import RidgeClassifier
    X = np.array([[0.0], [1.0], [2.0], [3.0]])
    model = RidgeClassifier().fit(X, ['a', 'a', 'b', 'b'])
    probs = class_probabilities(model, X)
    d = model.decision_function(X)
    np.testing.assert_allclose(probs[:, 1], 1 / (1 + np.exp(-d)))


def test_logistic_regression_uses_predict_proba(bundles):
    model = bundles['lr'].model
    X = synthetic.dataset(per_class=3).X
    np.testing.assert_allclose(class_probabilities(model, X), model.predict_proba(X))


def test_clear_frame_is_named_with_its_probability_and_mapped_action(bundles):
    actions = ActionMap.from_dict({'mapping': {'GO': {'action': 'GO', 'min_probability': 0.7}}})
    det = Detector(bundles['lr'], default_threshold=0.5, action_map=actions)
    r = det.update(POSE, frame('GO'))
    assert (r.name, r.action, r.reason) == ('GO', 'GO', '')
    assert r.probability == r.top_probability > 0.7
    r = det.update(POSE, frame('STOP'))
    assert (r.name, r.action) == ('STOP', '')  # unmapped class: no action


def test_per_class_threshold_rejects_below_and_accepts_above(bundles):
    bundle = bundles['lr']
    p_go = float(top_classes(bundle.model, POSE.pack(frame('GO'))[0][None])[1][0])
    strict = Detector(bundle, thresholds={'GO': min(1.0, p_go + 0.01)}, default_threshold=0.0)
    r = strict.update(POSE, frame('GO'))
    assert r.name == '' and r.top_name == 'GO' and r.reason.startswith('below threshold')
    assert strict.update(POSE, frame('STOP')).name == 'STOP'  # other classes: the default
    lenient = Detector(bundle, thresholds={'GO': p_go - 0.01}, default_threshold=1.0)
    assert lenient.update(POSE, frame('GO')).name == 'GO'
    assert lenient.update(POSE, frame('STOP')).name == ''


def test_report_thresholds_0_7_default_and_0_6_for_one_class(bundles):
    bundle = Bundle(ScaledModel(bundles['lr'].model, 0.0), bundles['lr'].classes, POSE, 'normalised', ('pose',))
    # alpha chosen so the top probability lands at 0.65: between the two thresholds
    base = bundles['lr'].model.predict_proba(POSE.pack(frame('LEFT'))[0][None])[0].max()
    bundle.model.alpha = (0.65 - 1 / 3) / (base - 1 / 3)
    det = Detector(bundle, thresholds=parse_thresholds({'LEFT': 0.6}, bundle.classes))
    assert det.threshold('GO') == 0.7
    r = det.update(POSE, frame('LEFT'))
    assert r.name == 'LEFT' and r.probability == pytest.approx(0.65, abs=1e-6)
    bundle.model.alpha = (0.65 - 1 / 3) / (bundles['lr'].model.predict_proba(
        POSE.pack(frame('GO'))[0][None])[0].max() - 1 / 3)
    assert det.update(POSE, frame('GO')).name == ''  # 0.65 < 0.7


def test_smoothing_needs_n_consecutive_frames_of_the_same_class(bundles):
    det = Detector(bundles['lr'], default_threshold=0.5, smoothing_frames=3)
    names = [det.update(POSE, frame(c, seed=i)).name
             for i, c in enumerate(['GO', 'GO', 'GO', 'GO', 'STOP', 'GO', 'GO', 'GO'])]
    assert names == ['', '', 'GO', 'GO', '', '', '', 'GO']
    assert det.update(POSE, frame('STOP')).reason == 'smoothing 1/3'


def test_smoother_resets_on_an_empty_frame():
    s = Smoother(2)
    assert [s.update(n) for n in ['A', 'A', '', 'A', 'A', 'B']] == ['', 'A', '', '', 'A', '']
    with pytest.raises(ValueError, match='whole number >= 1'):
        Smoother(0)


def test_frame_missing_a_required_part_has_an_empty_name_and_resets_smoothing(bundles):
    det = Detector(bundles['lr'], default_threshold=0.5, smoothing_frames=2)
    assert det.update(POSE, frame('GO')).name == ''
    r = det.update(POSE, {'pose': None})
    assert (r.name, r.probability, r.action, r.reason) == ('', 0.0, '', 'missing pose')
    assert det.update(POSE, frame('GO')).name == ''  # the streak started again
    assert det.update(POSE, frame('GO')).name == 'GO'


def test_wider_message_layout_is_read_and_a_narrower_one_refused(bundles):
    det = Detector(bundles['lr'], default_threshold=0.5)
    wide = Layout(('right_hand', 'left_hand', 'pose'))
    landmarks = dict(frame('GO'), right_hand=None, left_hand=None)
    assert det.update(wide, landmarks).name == 'GO'
    with pytest.raises(LayoutMismatchError, match='trained on pose .* carries right_hand'):
        det.update(Layout(('right_hand',)), {'right_hand': None})


def test_parse_thresholds_names_the_parameter():
    classes = ['GO', 'RIGHT']
    assert parse_thresholds({'RIGHT': 0.6}, classes) == {'RIGHT': 0.6}
    assert parse_thresholds('RIGHT:0.6, GO:0.8', classes) == {'RIGHT': 0.6, 'GO': 0.8}
    assert parse_thresholds('', classes) == {}
    with pytest.raises(ParameterError, match='thresholds: .*UP.* not a class'):
        parse_thresholds({'UP': 0.5}, classes)
    with pytest.raises(ParameterError, match='thresholds/GO must be <= 1'):
        parse_thresholds({'GO': 1.5}, classes)
    with pytest.raises(ParameterError, match='CLASS:PROBABILITY'):
        parse_thresholds('GO', classes)


def test_detector_refuses_bad_settings(bundles):
    with pytest.raises(ValueError, match='unknown classes UP'):
        Detector(bundles['lr'], thresholds={'UP': 0.5})
    with pytest.raises(ValueError, match='within \\[0, 1\\]'):
        Detector(bundles['lr'], default_threshold=1.2)
    with pytest.raises(ValueError, match='required part face is not read'):
        Detector(bundles['lr'], required_parts=('face',))


def test_overlay_box_sits_beside_the_left_ear():
    landmarks = frame('GO')
    landmarks['pose'][Pose.LEFT_EAR, :2] = (0.25, 0.5)
    assert overlay_anchor(landmarks, 640, 480) == (160, 240)
    assert overlay_anchor({'pose': None}, 640, 480) == (10, 10)
    image = np.zeros((480, 640, 3), np.uint8)
    result = FrameResult('GO', 0.91, 'GO', 'GO', 0.91, '')
    assert overlay_lines(result) == ['CLASS GO', 'PROB 0.91']
    draw_overlay(image, result, landmarks)
    ys, xs = np.nonzero(image.any(axis=2))
    assert 160 <= xs.min() <= 180 and 200 <= ys.min() <= 215  # right of and above the ear
    assert image[:, :150].sum() == 0  # nothing left of the ear


def config_lookup(values):
    from sk_tracking.core.params import MISSING
    return lambda name: values.get(name, MISSING)


def test_detector_config_reads_defaults_and_names_bad_parameters(tmp_path):
    config = detector_config(config_lookup({'model': 'arms', 'data_dir': str(tmp_path)}))
    assert (config.threshold, config.smoothing_frames, config.actions, config.image_topic) == (0.7, 1, '', '')
    assert config.data_dir == str(tmp_path) and config.required_parts is None
    home = detector_config(config_lookup({'model': 'arms'})).data_dir
    assert home.endswith('/.ros/sk_tracking') and '~' not in home
    for values, text in (({}, 'parameter model is required'),
                         ({'model': 'a', 'smoothing_frames': 0}, 'parameter smoothing_frames'),
                         ({'model': 'a', 'smoothing_frames': 2.5}, 'parameter smoothing_frames'),
                         ({'model': 'a', 'threshold': 'high'}, 'parameter threshold must be a number'),
                         ({'model': 'a', 'required_parts': 'tail'}, 'parameter required_parts'),
                         ({'model': 'a', 'thresholds': [0.6]}, 'parameter thresholds'),
                         ({'model': 'a', 'allow_outside_data_dir': 'maybe'}, 'allow_outside_data_dir')):
        with pytest.raises(ParameterError, match=text):
            detector_config(config_lookup(values))


def test_build_detector_loads_bundle_thresholds_and_actions(bundles, tmp_path):
    import os
    from sk_tracking.learning.models_folder import models_dir
    bundles['lr'].save(os.path.join(models_dir(str(tmp_path)), 'demo'))
    actions = tmp_path / 'actions.yaml'
    actions.write_text('mapping:\n  GO: {action: GO, min_probability: 0.5}\n')
    values = {'model': 'demo', 'data_dir': str(tmp_path), 'thresholds': {'LEFT': 0.6},
              'actions': str(actions), 'smoothing_frames': 2}
    det = build_detector(detector_config(config_lookup(values)))
    assert det.threshold('LEFT') == 0.6 and det.smoother.frames == 2
    assert det.action_map.lookup('GO', 0.9) == 'GO'
    for bad, text in (({'thresholds': {'UP': 0.5}}, 'parameter thresholds'),
                      ({'actions': str(tmp_path / 'none.yaml')}, 'parameter actions'),
                      ({'model': 'other'}, 'parameter model: .*no such bundle'),
                      ({'required_parts': 'face'}, 'parameter required_parts')):
        with pytest.raises(ParameterError, match=text):
            build_detector(detector_config(config_lookup(dict(values, **bad))))
