"""Small motion models for the motion tests, trained only on generated data.

``seed_recordings(hand)`` performs two takes per class with ``hand`` (synthetic paths,
see ``motion_synthetic``); ``train_generated(hand)`` turns them into generated windows
with ``sk_tracking.motion.augmentation`` and trains with the trainer's machinery. Kept small (40
windows per take, logistic regression) so a test session trains in about a second.
"""

import functools

import motion_synthetic as ms
import numpy as np

from sk_tracking import motion
from sk_tracking.data import dataset as datasets
from sk_tracking.learning import training
from sk_tracking.motion import augmentation as augment

FPS = 30.0


def seed_recordings(hand, fps=FPS, rng=None, tremor_frames=None):
    """Two recorded takes per class (still included), with the given hand shape."""
    rng = rng if rng is not None else np.random.default_rng(11)
    recordings = []
    for kind in motion.MOTION_CLASSES:
        for take in range(2):
            if kind == motion.STILL:
                frames = ms.perform('still', hand, (0.5, 0.5), fps, 1.6, rng=rng, tremor_frames=tremor_frames)
            else:
                frames = ms.perform(kind, hand, (0.45 + 0.05 * take, 0.5), fps, 0.6 + 0.2 * take,
                                    3.0 + 1.0 * take, rng=rng, tremor_frames=tremor_frames)
            recordings.append(augment.Recording('%s_take%d' % (kind, take), kind, frames, fps))
    return recordings


def train_on(recordings, samples=40, algorithms=('lr',), seed=3):
    """(TrainingResult, generated rows, labels): a model trained on generated windows only."""
    rows, labels, groups = augment.generate_windows(recordings, samples, np.random.default_rng(seed),
                                                    motion.DEFAULT_WINDOW_S, motion.DEFAULT_N_FRAMES)
    dataset = datasets.Dataset(rows, np.asarray(labels), motion.FRAME_LAYOUT,
                               np.asarray(groups, dtype=object), {}, '')
    return training.train(dataset, algorithms=algorithms, features=motion.FEATURE_KIND), rows, labels


@functools.lru_cache(maxsize=None)
def synthetic_model():
    """A model trained on windows generated from takes of ``ms.synthetic_hand()``."""
    return train_on(seed_recordings(ms.synthetic_hand()))[0].model


def recogniser(model, **trigger):
    return motion.MotionRecogniser(model, motion.MotionWindow(motion.DEFAULT_WINDOW_S, motion.DEFAULT_N_FRAMES),
                                   motion.MotionTrigger(**trigger))


def fired(model, frames, stamps, **trigger):
    """[(stamp_s, name, probability)] of every fire over a take."""
    rec = recogniser(model, **trigger)
    out = []
    for stamp, hand in zip(stamps, frames):
        result = rec.update(stamp, hand)
        if result.name:
            out.append((float(stamp), result.name, result.probability))
    return out
