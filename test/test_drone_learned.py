"""The learned drone interpreter: an MLP trained through the trainer on real hand landmarks."""

import os

import hand_media
import media
import numpy as np
import pytest

from sk_tracking.control.drone_commander import DroneCommander
from sk_tracking.control.drone_commands import DroneConfig, DroneConfigError
from sk_tracking.control.drone_interpreters import LearnedInterpreter, as_right_hand
from sk_tracking.data import dataset as datasets
from sk_tracking.learning import bundle
from sk_tracking.learning import models_folder
from sk_tracking.learning import training
from sk_tracking.perception.layout import Layout
from sk_tracking.rules.hand import ExtensionRules

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAYOUT = Layout(('right_hand',))
VIDEO = 'video/asl_hand_13s__tfjs.mp4'


pytestmark = pytest.mark.slow  # real media through MediaPipe over many frames: make test only, not make test-fast


@pytest.fixture(scope='module')
def recorded():
    """Real hands of the ASL video and the photos, labelled by the drone rule set (the teacher)."""
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    from sk_tracking.perception.source_registry import open_source
    rules, rows, labels, groups = ExtensionRules(), [], [], []
    with open_source(media.shared(VIDEO)) as source, \
            LandmarkDetector('hands', ('right_hand', 'left_hand')) as detector:
        for frame in source:
            det = detector.process(frame.image)
            for side, hand in det.landmarks.items():
                if hand is not None:
                    g = rules.classify(hand, det.width, det.height).gesture
                    if g != 'none':
                        rows.append(as_right_hand(hand, side).ravel())
                        labels.append(g)
                        groups.append('asl_%d' % (frame.index // 40))  # takes of 1.6 s
    return np.array(rows), np.array(labels), np.array(groups)


@pytest.fixture(scope='module')
def trained(recorded, tmp_path_factory):
    X, y, groups = recorded
    keep = np.isin(y, [c for c in set(y) if (y == c).sum() >= 5])
    dataset = datasets.Dataset(X[keep], y[keep], LAYOUT, groups[keep], {}, '')
    result = training.train(dataset, algorithms=('mlp',), split='stratified')
    data_dir = tmp_path_factory.mktemp('data')
    path = os.path.join(models_folder.models_dir(str(data_dir)), 'drone_hands' + bundle.EXTENSION)
    bundle.Bundle.from_training(result, source='asl video').save(path)
    return result, str(data_dir)


def test_mlp_learns_the_recorded_hands(trained):
    result, _ = trained
    assert result.chosen == 'mlp'
    print('mlp test accuracy %.3f on %d rows' % (result.results['mlp'].accuracy, result.n_test))
    assert result.results['mlp'].accuracy >= 0.9


def test_loaded_bundle_names_the_photos_and_steers(trained):
    _, data_dir = trained
    interp = LearnedInterpreter.load('drone_hands', data_dir)
    det = hand_media.detect(hand_media.FIST)
    gesture, probability = interp.interpret(det.landmarks['right_hand'], det.width, det.height)
    print('fist photo: %s %.3f' % (gesture, probability))
    # Fixed expectations: the photo is a clear fist, so the model is sure of it (above the
    # YAML's 0.95), and LAND (hold_frames 6) fires exactly once in 8 frames.
    assert gesture == 'fist' and 0.95 <= probability <= 1.0
    commander = DroneCommander(DroneConfig.from_yaml(os.path.join(ROOT, 'config', 'drone_gestures.yaml')))
    fired = [c.topic for _ in range(8) for c in commander.update(gesture, probability).fire]
    assert fired == ['land']
    # The same gesture below the YAML's min_probability never fires.
    commander.reset()
    assert [c for _ in range(8) for c in commander.update(gesture, 0.94).fire] == []


def test_learned_interpreter_refuses_a_missing_model_naming_the_parameter(tmp_path):
    with pytest.raises(DroneConfigError, match='parameter model'):
        LearnedInterpreter.load('', str(tmp_path))
    with pytest.raises(DroneConfigError, match='parameter model'):
        LearnedInterpreter.load('nothing_here', str(tmp_path))
