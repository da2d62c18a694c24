"""Motion models trained only on generated data, tested on real MediaPipe hand landmarks.

Honest list of what is real and what is synthetic:

- Training: two takes per class of a *real* hand shape (MediaPipe on a real photo or
  video frame) moved along *synthetic* paths; the model sees only windows the Bézier
  generator made from them.
- ``asl`` tests (../shared/media, skipped in a fresh clone): the ASL video's landmarks
  are entirely real (a real hand signing in place, with MediaPipe's own jitter): no
  motion may fire on them. Then the same real frame sequence (real finger motion and
  jitter) is carried along synthetic swipe and circle paths: those must be recognised.
- ``registry`` test (runs in a fresh clone): real hand shapes from the registry video
  (other frames than the training one, each held fixed) carried along synthetic paths
  with synthetic jitter.
"""

import hand_media
import motion_media
import motion_models as mm
import motion_synthetic as ms
import numpy as np
import pytest


pytestmark = pytest.mark.slow  # real media through MediaPipe over many frames: make test only, not make test-fast


@pytest.fixture(scope='module')
def photo_model():
    """Trained on generated windows from takes of the index-up photo's real hand."""
    hand = hand_media.found_hands(hand_media.detect(hand_media.INDEX_UP))
    hand = motion_media.scaled(next(iter(hand.values())))
    return mm.train_on(mm.seed_recordings(hand))[0].model


def test_the_real_asl_hand_signing_in_place_fires_nothing(photo_model):
    frames = motion_media.asl_frames()
    assert len(frames) >= 300
    take = np.concatenate([frames, frames[::-1], frames])  # 39 s of real frames, played on and back
    stamps = np.arange(len(take)) / motion_media.ASL_FPS
    fires = mm.fired(photo_model, take, stamps)
    minutes = stamps[-1] / 60.0
    assert fires == [], 'false fires per minute on real still hands: %.2f %s' % (len(fires) / minutes, fires)


def _recognised(model, kinds, hand, tremor, fps, seed):
    # Real frames bring their own jitter; a fixed hand gets the synthetic 0.002.
    frames, stamps, _ = ms.sequence(kinds, hand, fps=fps, rest_s=2.0, rng=np.random.default_rng(seed),
                                    tremor_frames=tremor, jitter=0.0 if tremor is not None else 0.002)
    return [n for _, n, _ in mm.fired(model, frames, stamps)]


@pytest.mark.parametrize('kind', ms.MOVING)
def test_the_real_asl_hand_carried_along_paths_is_recognised(photo_model, kind):
    real = motion_media.asl_frames()
    tremor = np.asarray([motion_media.scaled(f, 0.09) for f in real[100:250]])
    assert _recognised(photo_model, [kind], tremor[0], tremor, motion_media.ASL_FPS, 31) == [kind]


def test_real_registry_hands_carried_along_paths_are_recognised():
    """Trained on the first hand found; tested on three other real hands (other frames, other poses)."""
    hands = motion_media.registry_hands()
    model = mm.train_on(mm.seed_recordings(hands[0]))[0].model
    held_back = [hands[len(hands) // 3], hands[len(hands) // 2], hands[-1]]
    got = [_recognised(model, list(ms.MOVING), hand, None, 30.0, 41 + k) for k, hand in enumerate(held_back)]
    assert got == [list(ms.MOVING)] * len(held_back)
