"""Motion recognition on synthetic trajectories: every class recognised, still and drift never fired.

Everything here is synthetic: a made-up hand shape (``motion_synthetic.synthetic_hand``)
moved along made-up paths. The model is trained only on windows generated (cubic
Bézier, ``sk_tracking.motion.augmentation``) from two synthetic takes per class, and tested on
takes with other hand sizes, swipe lengths, speeds and positions.
"""

import motion_models as mm
import motion_synthetic as ms
import numpy as np
import pytest

from sk_tracking import motion
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.learning.probabilities import class_probabilities

HELD_BACK = [  # (palm length, amplitude in palms, duration s, start)
    (0.06, 2.6, 0.5, (0.40, 0.45)),
    (0.11, 4.2, 0.9, (0.55, 0.55)),
]


@pytest.mark.parametrize('kind', ms.MOVING)
@pytest.mark.parametrize('palm, amplitude, duration_s, start', HELD_BACK)
def test_each_motion_class_is_recognised_once(kind, palm, amplitude, duration_s, start):
    frames, stamps, spans = ms.sequence([kind], ms.synthetic_hand(palm), rest_s=2.0, start_xy=start,
                                        duration_s=duration_s, amplitude_palms=amplitude,
                                        rng=np.random.default_rng(21))
    fires = mm.fired(mm.synthetic_model(), frames, stamps)
    assert [name for _, name, _ in fires] == [kind]
    end_s = stamps[spans[0][2]]
    assert end_s <= fires[0][0] <= end_s + 1.0, 'fired %.2f s after the stroke ended' % (fires[0][0] - end_s)


@pytest.mark.slow
def test_six_motions_in_one_take_fire_in_order_with_slow_returns():
    """The hand drifts back to the start between motions at 0.8 palm lengths/s: no extra fires."""
    frames, stamps, _ = ms.sequence(list(ms.MOVING), ms.synthetic_hand(0.08), rest_s=2.0,
                                    return_palms_per_s=0.8, rng=np.random.default_rng(5))
    assert [n for _, n, _ in mm.fired(mm.synthetic_model(), frames, stamps)] == list(ms.MOVING)


def _still_minutes(rng, minutes=2.0):
    """Rest with jitter, then slow drift in eight directions (0.3 to 0.9 palms/s), repeated."""
    hand = ms.synthetic_hand(0.08)
    chunks, at = [], np.array([0.5, 0.5])
    while sum(len(c) for c in chunks) < minutes * 60 * mm.FPS:
        chunks.append(ms.perform('still', hand, at, mm.FPS, 2.0, rng=rng))
        angle, speed = rng.uniform(0, 2 * np.pi), rng.uniform(0.3, 0.9)
        v = speed * np.array([np.cos(angle), np.sin(angle)])
        drift = ms.perform('still', hand, at, mm.FPS, 3.0, rng=rng, drift_palms_per_s=tuple(v))
        chunks.append(drift)
        at = np.clip(drift[-1, 0, :2], 0.2, 0.8)
    frames = np.concatenate(chunks)
    return frames, np.arange(len(frames)) / mm.FPS


@pytest.mark.slow
def test_still_and_slow_drift_are_never_fired():
    frames, stamps = _still_minutes(np.random.default_rng(8))
    fires = mm.fired(mm.synthetic_model(), frames, stamps)
    minutes = stamps[-1] / 60.0
    assert minutes >= 1.99
    assert fires == [], 'false fires per minute: %.2f (%s)' % (len(fires) / minutes, fires[:5])


def test_the_window_is_confident_for_many_frames_but_fires_once():
    """The drone report's buffer problem: without the trigger, one swipe would fire on many frames."""
    frames, stamps, _ = ms.sequence(['swipe_left'], ms.synthetic_hand(), rest_s=2.0,
                                    rng=np.random.default_rng(2))
    model = mm.synthetic_model()
    window = motion.MotionWindow()
    confident = 0
    for stamp, hand in zip(stamps, frames):
        window.add(stamp, hand)
        row = window.row()
        if row is not None:
            p = class_probabilities(model, row[None])[0]
            confident += int(p[list(model.classes_).index('swipe_left')] >= 0.8)
    assert confident >= 5
    assert [n for _, n, _ in mm.fired(model, frames, stamps)] == ['swipe_left']


def test_waving_without_rest_fires_at_most_once_until_the_hand_settles():
    hand = ms.synthetic_hand()
    rng = np.random.default_rng(4)
    chunks = [ms.perform('still', hand, (0.45, 0.5), mm.FPS, 2.0, rng=rng)]
    for i in range(6):  # left, right, left, ... with no rest between strokes
        start = chunks[-1][-1, 0, :2]
        chunks.append(ms.perform('swipe_left' if i % 2 == 0 else 'swipe_right', hand, start, mm.FPS, 0.6, 3.5,
                                 rng=rng))
    wave = np.concatenate(chunks)
    rest = ms.perform('still', hand, wave[-1, 0, :2], mm.FPS, 2.0, rng=rng)
    frames = np.concatenate([wave, rest, ms.perform('swipe_up', hand, rest[-1, 0, :2], mm.FPS, 0.7, 3.5, rng=rng),
                             ms.perform('still', hand, (0.45, 0.3), mm.FPS, 1.5, rng=rng)])
    stamps = np.arange(len(frames)) / mm.FPS
    names = [n for _, n, _ in mm.fired(mm.synthetic_model(), frames, stamps)]
    in_wave = [n for (s, n, _) in mm.fired(mm.synthetic_model(), frames, stamps) if s < len(wave) / mm.FPS]
    assert len(in_wave) <= 1
    assert names[-1] == 'swipe_up'


def test_a_longer_refractory_period_suppresses_the_next_motion():
    frames, stamps, _ = ms.sequence(['swipe_left', 'swipe_right'], ms.synthetic_hand(), rest_s=1.6,
                                    rng=np.random.default_rng(6))
    model = mm.synthetic_model()
    assert [n for _, n, _ in mm.fired(model, frames, stamps)] == ['swipe_left', 'swipe_right']
    assert [n for _, n, _ in mm.fired(model, frames, stamps, refractory_s=3.0)] == ['swipe_left']


def test_losing_the_hand_resets_the_window_and_reports_no_hand():
    rec = mm.recogniser(mm.synthetic_model())
    hand = ms.synthetic_hand()
    hand[:, :2] += 0.5
    for i in range(60):
        rec.update(i / 30.0, hand)
    assert rec.window.ready
    result = rec.update(2.0, None)
    assert (result.name, result.hand_seen) == ('', False)
    assert not rec.window.ready


def test_window_restarts_on_a_gap_or_time_going_back():
    window = motion.MotionWindow(window_s=1.0, n_frames=10, max_gap_s=0.3)
    hand = ms.synthetic_hand()
    for i in range(40):
        window.add(i / 30.0, hand)
    assert window.ready and window.row().shape == (10 * 84,)
    window.add(39 / 30.0 + 0.5, hand)
    assert not window.ready
    for i in range(40):
        window.add(10 + i / 30.0, hand)
    window.add(5.0, hand)
    assert not window.ready


def test_features_ignore_position_hand_size_and_tempo():
    hand = ms.synthetic_hand(0.08)
    a = ms.perform('circle_cw', hand, (0.4, 0.5), 30, 0.7, 3.0, jitter=0.0)
    big = ms.synthetic_hand(0.12)
    b = ms.perform('circle_cw', big, (0.6, 0.4), 30, 1.1, 3.0, jitter=0.0)
    rows = [motion.resample_in_time(np.arange(len(f)) / 30.0, f.reshape(len(f), -1),
                                    np.linspace(0, (len(f) - 1) / 30.0, 30)).ravel() for f in (a, b)]
    feats = motion.MotionFeatures().fit(np.asarray(rows)).transform(np.asarray(rows))
    per = 2 * motion.DEFAULT_N_POINTS + 8
    shape = np.ones(feats.shape[1], dtype=bool)
    shape[[per - 2, per - 1, 2 * per - 2, 2 * per - 1]] = False  # path length in the first/last fifth: tempo
    assert np.allclose(feats[0][shape], feats[1][shape], rtol=0.03, atol=0.05)
    ccw = ms.perform('circle_ccw', hand, (0.4, 0.5), 30, 0.7, 3.0, jitter=0.0)
    row = motion.resample_in_time(np.arange(len(ccw)) / 30.0, ccw.reshape(len(ccw), -1),
                                  np.linspace(0, (len(ccw) - 1) / 30.0, 30)).ravel()
    other = motion.MotionFeatures().fit(row[None]).transform(row[None])[0]
    n = motion.DEFAULT_N_POINTS * 2
    assert np.sign(other[n + 5]) == -np.sign(feats[0][n + 5]) != 0  # signed area: the turning direction


def test_features_refuse_rows_that_are_not_whole_frames():
    with pytest.raises(motion.MotionError, match='n_frames x 84'):
        motion.MotionFeatures().fit(np.zeros((2, 100)))


def _lookup(values):
    return lambda name: values.get(name, MISSING)


@pytest.mark.parametrize('name, value', [
    ('model', ''), ('hand', 'third_hand'), ('threshold', 1.5), ('peak_frames', 0), ('refractory_s', -1),
    ('settle_speed_palms_per_s', 0.0), ('max_gap_s', 'long'),
])
def test_bad_parameters_are_named(name, value):
    values = {'model': 'm'}
    values[name] = value
    with pytest.raises(ParameterError, match='parameter %s' % name):
        motion.motion_config(_lookup(values))


def test_defaults_are_read():
    config = motion.motion_config(_lookup({'model': 'm'}))
    assert (config.hand, config.threshold, config.peak_frames, config.refractory_s) == ('any', 0.8, 3, 1.0)
