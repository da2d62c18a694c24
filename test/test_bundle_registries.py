"""The bundle allow-list and the trainer's registries are complete at import.

What a bundle may hold must not depend on which modules happened to be imported
before it is loaded: a fresh interpreter that imports only ``sk_tracking.learning.bundle`` loads
every kind of bundle the package's trainers write (each algorithm, each feature kind,
the drone's MLP, motion models), and importing the drone or motion modules changes none
of the registries.
"""

import json
import os
import subprocess
import sys

import motion_models as mm
import motion_synthetic as ms
import numpy as np
import pytest
import synthetic

from sk_tracking import motion
from sk_tracking.data import dataset
from sk_tracking.learning import algorithms
from sk_tracking.learning import bundle
from sk_tracking.learning import models_folder
from sk_tracking.learning import features
from sk_tracking.learning import training
from sk_tracking.perception.layout import Layout

FAST = {'rf': {'n_estimators': 3}, 'gb': {'n_estimators': 3}, 'mlp': {'max_iter': 50}}


pytestmark = pytest.mark.system  # starts programs (ROS, Xvfb, commands): make test only, not make test-fast


def _quiet_train(dataset, algorithm, kind, params=None):
    import warnings
    from sklearn.exceptions import ConvergenceWarning
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', ConvergenceWarning)
        return training.train(dataset, algorithms=(algorithm,), features=kind,
                              params=params or {algorithm: dict(FAST.get(algorithm, {}))})


@pytest.fixture(scope='module')
def every_bundle(tmp_path_factory):
    """One saved bundle per (algorithm, feature kind) the trainers can produce."""
    data_dir = str(tmp_path_factory.mktemp('data'))
    pose = synthetic.dataset()
    hand = dataset.Dataset(pose.X[:, :84], pose.y, Layout(('right_hand',)), None, {}, '')
    saved = {}
    for algorithm in algorithms.ALGORITHMS:
        for kind in algorithms.FEATURE_KINDS:
            result = _quiet_train(pose, algorithm, kind)
            saved['%s-%s' % (algorithm, kind)] = bundle.Bundle.from_training(result).save(
                os.path.join(models_folder.models_dir(data_dir), '%s-%s' % (algorithm, kind)))
    # The drone's learned interpreter: an MLP on one hand, with each optimiser.
    for solver in ('adam', 'sgd'):
        result = _quiet_train(hand, 'mlp', 'normalised', {'mlp': {'solver': solver, 'max_iter': 50}})
        saved['drone-' + solver] = bundle.Bundle.from_training(result).save(
            os.path.join(models_folder.models_dir(data_dir), 'drone-' + solver))
    recordings = mm.seed_recordings(ms.synthetic_hand())
    for algorithm in ('lr', 'rf', 'mlp'):
        result, _, _ = mm.train_on(recordings, samples=5, algorithms=(algorithm,))
        result.settings['motion'] = {'window_s': motion.DEFAULT_WINDOW_S, 'n_frames': motion.DEFAULT_N_FRAMES}
        saved['motion-' + algorithm] = bundle.Bundle.from_training(result).save(
            os.path.join(models_folder.models_dir(data_dir), 'motion-' + algorithm))
    return data_dir, saved


def test_every_type_a_trainer_produces_is_on_the_allow_list(every_bundle):
    import skops.io as sio
    _, saved = every_bundle
    import zipfile
    for name, path in saved.items():
        with zipfile.ZipFile(path) as z:
            untrusted = sio.get_untrusted_types(data=z.read('model.skops'))
        assert set(untrusted) <= set(bundle.TRUSTED_TYPES), name
    for kind, cls in features.FEATURES.items():
        assert '%s.%s' % (cls.__module__, cls.__name__) in bundle.TRUSTED_TYPES, kind


def test_a_fresh_interpreter_importing_only_the_bundle_module_loads_every_bundle(every_bundle):
    data_dir, saved = every_bundle
    code = '''
import json, sys
from sk_tracking.learning import bundle
before = sorted(m for m in sys.modules if m in ('sk_tracking.control.drone_interpreters', 'sk_tracking.motion',
                                                'sk_tracking.learning.training', 'sk_tracking.learning.features'))
loaded = {}
for name in json.loads(sys.argv[2]):
    b = bundle.load(name, sys.argv[1])
    loaded[name] = [b.features, list(b.classes)]
print(json.dumps({'before': before, 'loaded': loaded}))
'''
    out = subprocess.run([sys.executable, '-c', code, data_dir, json.dumps(sorted(saved))],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    doc = json.loads(out.stdout.strip().splitlines()[-1])
    assert doc['before'] == []  # nothing registered anything before the loads
    assert sorted(doc['loaded']) == sorted(saved)
    assert doc['loaded']['motion-mlp'][0] == 'motion'
    assert doc['loaded']['drone-sgd'][0] == 'normalised'


def test_importing_drone_and_motion_changes_no_registry():
    code = '''
import json, sys
from sk_tracking.learning import bundle
from sk_tracking.learning import features
from sk_tracking.learning import algorithms
snap = lambda: [list(bundle.TRUSTED_TYPES), sorted(features.FEATURES), list(algorithms.ALGORITHMS)]
before = snap()
from sk_tracking import motion
from sk_tracking.control import drone_commands, drone_interpreters
from sk_tracking.commands import train_motion
try:
    drone_interpreters.LearnedInterpreter.load('missing', '/nonexistent')
except drone_commands.DroneConfigError:
    pass
print(json.dumps({'same': snap() == before, 'before': before,
                  'hooks': [n for n in ('register_mlp', 'register_motion', 'trust_type')
                            if hasattr(drone_interpreters, n) or hasattr(motion, n) or hasattr(bundle, n)]}))
'''
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-3000:]
    doc = json.loads(out.stdout.strip().splitlines()[-1])
    assert doc['same'] and doc['hooks'] == []
    types, kinds, algorithms = doc['before']
    assert 'sk_tracking.learning.motion_features.MotionFeatures' in types
    assert kinds == ['motion', 'normalised', 'raw']
    assert algorithms == ['lr', 'rc', 'rf', 'gb', 'mlp']


def test_the_drone_interpreter_and_the_motion_loader_take_their_bundles_directly(every_bundle):
    from sk_tracking.control.drone_interpreters import LearnedInterpreter
    data_dir, _ = every_bundle
    interp = LearnedInterpreter.load('drone-adam', data_dir)
    gesture, probability = interp.interpret(np.full((21, 4), 0.5), 640, 480)
    assert gesture in interp.bundle.classes and 0.0 <= probability <= 1.0
    loaded, window_s, n_frames = motion.load_motion_bundle('motion-lr', data_dir)
    assert loaded.features == 'motion' and (window_s, n_frames) == (motion.DEFAULT_WINDOW_S,
                                                                     motion.DEFAULT_N_FRAMES)
