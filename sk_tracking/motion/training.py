"""Training motion classifiers into bundles, and loading them back."""

import os

from sk_tracking.learning.motion_features import FEATURE_KIND, MotionError
from sk_tracking.motion.dataset import load_motion_dataset
from sk_tracking.motion.window import DEFAULT_WINDOW_S


def train_motion(csv_path, out, algorithms=('lr', 'rf'), test_size=0.3, random_state=1234, split='auto',
                 params=None):
    """Trains a motion classifier with the trainer's machinery and saves a bundle.

    Args:
        csv_path: a motion dataset (see :func:`save_motion_dataset`).
        out: the bundle path.
        algorithms: trainer algorithm names (``sk_tracking.learning.algorithms.ALGORITHMS``).
        test_size, random_state, split, params: see ``sk_tracking.learning.training.train``.

    Returns:
        (TrainingResult, bundle path). The bundle's ``metrics.settings.motion`` holds
        ``window_s`` and ``n_frames``, which the live window must use.
    """
    from sk_tracking.learning import training
    from sk_tracking.learning.bundle import Bundle
    dataset = load_motion_dataset(csv_path)
    result = training.train(dataset, algorithms=algorithms, features=FEATURE_KIND, test_size=test_size,
                            random_state=random_state, split=split, params=params)
    result.settings['motion'] = {'window_s': float(dataset.metadata.get('window_s', DEFAULT_WINDOW_S)),
                                 'n_frames': int(dataset.metadata['n_frames'])}
    path = Bundle.from_training(result, source=os.path.abspath(csv_path)).save(out)
    return result, path


def load_motion_bundle(model, data_dir, allow_outside=False):
    """Loads a motion bundle and its window settings.

    Returns:
        (bundle, window_s, n_frames).

    Raises:
        MotionError: when the bundle is not a motion model; BundleError from loading.
    """
    from sk_tracking.learning import bundle as bundles
    loaded = bundles.load(model, data_dir, allow_outside)
    settings = (loaded.metrics.get('settings') or {}).get('motion')
    if loaded.features != FEATURE_KIND or not settings:
        raise MotionError('%s is not a motion model (features %r); train one with '
                          '"python -m sk_tracking train-motion"' % (loaded.path, loaded.features))
    return loaded, float(settings['window_s']), int(settings['n_frames'])
