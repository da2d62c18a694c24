"""Many motion windows from a few recorded motions, with cubic Bézier curves.

The drone report's idea, for :mod:`sk_tracking.motion`: recording the same swipe five
hundred times is not practical, so a few recordings per class are turned into many
samples. For one recorded motion (the frames of one take, 21 hand landmarks each):

1. Two interior frames are sampled from the recording at random (one in each third of
   it, not always the same ones); the first and last frames are kept as they are.
2. A cubic Bézier curve is fitted through these four hands, per landmark: it starts at
   the first frame, ends at the last, and passes through the two sampled frames (the
   two inner control points are solved for, so the curve goes through the samples).
   One curve in the 63-dimensional space of (x, y, z) x 21 landmarks is exactly one
   cubic per landmark coordinate with shared parameters, which keeps the hand whole.
3. Many points are taken on the curve: a random number of frames (the motion performed
   faster or slower), at parameters eased by a random amount (slow start and end).
4. A random offset per sample: the whole path shifted in the image, its size scaled
   about its start (the hand shape is not scaled), small per-frame jitter, and for
   ``still`` recordings a slow random drift. Every sample is different, and each is
   still the recorded motion.

Each sample is then set in a window as the live recogniser sees it at the end of a
stroke (:func:`embed_in_window`): rest before it, the motion, a short rest after it,
the last ``window_s`` seconds resampled to ``n_frames`` frames.

Uses the ``bezier`` package for the curves. Nothing here imports rospy.
"""

import collections

import numpy as np

from sk_tracking.learning.motion_features import HAND_LANDMARKS, MotionError, palm_length, resample_in_time
from sk_tracking.motion.window import STILL, pick_hand
from sk_tracking.perception.landmarks import Hand
from sk_tracking.perception.layout import VALUES_PER_LANDMARK

Recording = collections.namedtuple('Recording', ['name', 'label', 'frames', 'fps'])
Recording.__doc__ = """One recorded motion.

Attributes:
    name: where it came from (source name and take number), for grouped splits.
    label: its class.
    frames: array (n, 21, 4) of hand landmarks, normalised image coordinates.
    fps: frames per second of the recording.
"""

#: Sample variation defaults (fractions, normalised image units, palm lengths per second).
DEFAULTS = {
    'speed_range': (0.7, 1.4),    # duration factor range of a generated sample
    'shift': 0.15,                # +- image-units shift of the whole path
    'scale': 0.25,                # path size factor 1 +- scale
    'jitter': 0.002,              # per-frame landmark noise, image units
    'drift_palms_per_s': 1.0,     # the fastest drift of a generated still sample
    'rest_after_s': (0.05, 0.35), # rest after the motion, at the end of the window
}


def recordings_from_dataset(dataset, hand='any', fps=30.0, min_frames=8):
    """The recorded motions of a per-frame project dataset.

    One recording is a run of consecutive rows with the same class inside one source
    (the metadata's sources; the whole file when there are none). Frames where the
    tracked hand is absent are left out.

    Args:
        dataset: a ``sk_tracking.data.dataset.Dataset`` (``read_dataset`` of a recorded CSV).
        hand: 'right_hand', 'left_hand' or 'any' (per row, the right hand if present).
        fps: the recording's frame rate (the CSV holds no times).
        min_frames: shorter runs are skipped.

    Returns:
        list of :class:`Recording`.

    Raises:
        MotionError: when the layout has no hand part, or no run is long enough.
    """
    hand_parts = [p for p in dataset.layout.parts if p in ('right_hand', 'left_hand')]
    if not hand_parts or (hand != 'any' and hand not in hand_parts):
        raise MotionError('%s: the dataset carries %s, no %s' % (
            dataset.path, ','.join(dataset.layout.parts), 'hand' if hand == 'any' else hand))
    groups = dataset.groups if dataset.groups is not None else np.array([''] * len(dataset.y), dtype=object)
    out = []
    start = 0
    n = len(dataset.y)
    for i in range(1, n + 1):
        if i < n and dataset.y[i] == dataset.y[start] and groups[i] == groups[start]:
            continue
        frames = []
        for row in dataset.X[start:i]:
            arr = pick_hand(dataset.layout.unpack(row), hand)
            if arr is not None:
                frames.append(arr)
        if len(frames) >= min_frames:
            name = '%s#%d' % (groups[start] or 'take', len(out))
            out.append(Recording(name, str(dataset.y[start]), np.asarray(frames), float(fps)))
        start = i
    if not out:
        raise MotionError('%s: no run of %d or more frames with a hand' % (dataset.path, min_frames))
    return out


def _ease(t, amount):
    """``t`` in [0, 1] mixed with smoothstep by ``amount`` in [0, 1] (slow start and end)."""
    return (1.0 - amount) * t + amount * (3.0 * t ** 2 - 2.0 * t ** 3)


def bezier_through(frames, rng):
    """A cubic Bézier ``bezier.Curve`` through the first, two sampled and the last frame.

    Args:
        frames: array (n >= 4, 21, 4).
        rng: numpy Generator (picks the two interior frames).

    Returns:
        (curve, (i1, i2)): the curve over the flattened (x, y, z) of the 21 landmarks
        (dimension 63) and the sampled frame indices.
    """
    import bezier
    n = len(frames)
    if n < 4:
        raise MotionError('a recording needs at least 4 frames for a cubic curve, got %d' % n)
    xyz = frames[:, :, :3].reshape(n, -1)
    i1 = int(rng.integers(max(1, n // 6), max(2, n // 2)))
    i2 = int(rng.integers(max(i1 + 1, n // 2), max(i1 + 2, n - n // 6)))
    i2 = min(i2, n - 2) if i2 > i1 else i1 + 1
    t1, t2 = i1 / (n - 1.0), i2 / (n - 1.0)
    p0, p3 = xyz[0], xyz[-1]

    def basis(t):
        return ((1 - t) ** 3, 3 * (1 - t) ** 2 * t, 3 * (1 - t) * t ** 2, t ** 3)
    b1, b2 = basis(t1), basis(t2)
    # Solve for the inner control points so the curve passes through frames i1 and i2.
    a = np.array([[b1[1], b1[2]], [b2[1], b2[2]]])
    rhs = np.stack([xyz[i1] - b1[0] * p0 - b1[3] * p3, xyz[i2] - b2[0] * p0 - b2[3] * p3])
    p1, p2 = np.linalg.solve(a, rhs)
    nodes = np.asfortranarray(np.stack([p0, p1, p2, p3], axis=1))
    return bezier.Curve(nodes, degree=3), (i1, i2)


def generate_sample(recording, rng, speed_range=DEFAULTS['speed_range'], shift=DEFAULTS['shift'],
                    scale=DEFAULTS['scale'], jitter=DEFAULTS['jitter'],
                    drift_palms_per_s=DEFAULTS['drift_palms_per_s']):
    """One new motion from a recording (see the module docstring).

    Args:
        recording: a :class:`Recording`.
        rng: numpy Generator.
        speed_range: (low, high) factors on the recording's duration.
        shift: largest shift of the whole path, normalised image units.
        scale: the path's size is multiplied by a factor in 1 +- scale.
        jitter: standard deviation of per-frame noise, normalised image units.
        drift_palms_per_s: for ``still`` recordings, the largest speed of a random drift.

    Returns:
        array (m, 21, 4) at the recording's frame rate.
    """
    frames = np.asarray(recording.frames, dtype=np.float64)
    curve, _ = bezier_through(frames, rng)
    n_out = max(4, int(round(len(frames) * rng.uniform(*speed_range))))
    s = _ease(np.linspace(0.0, 1.0, n_out), rng.uniform(0.0, 1.0))
    xyz = curve.evaluate_multi(np.asfortranarray(s)).T.reshape(n_out, HAND_LANDMARKS, 3)
    # Visibility from the nearest recorded frame.
    nearest = np.clip(np.round(s * (len(frames) - 1)).astype(int), 0, len(frames) - 1)
    out = np.concatenate([xyz, frames[nearest, :, 3:4]], axis=2)
    start = out[0, Hand.WRIST, :2].copy()
    factor = 1.0 + rng.uniform(-scale, scale)
    # Scale the path (every frame's offset from the start), not the hand.
    wrist = out[:, Hand.WRIST, :2]
    out[:, :, :2] += ((wrist - start) * (factor - 1.0))[:, None, :]
    out[:, :, :2] += rng.uniform(-shift, shift, size=2)
    if recording.label == STILL and drift_palms_per_s > 0:
        palm = float(np.median(palm_length(frames)))
        angle = rng.uniform(0.0, 2.0 * np.pi)
        speed = rng.uniform(0.0, drift_palms_per_s) * palm / recording.fps
        steps = np.arange(n_out)[:, None] * speed * np.array([np.cos(angle), np.sin(angle)])
        out[:, :, :2] += steps[:, None, :]
    out[:, :, :2] += rng.normal(0.0, jitter, size=(n_out, HAND_LANDMARKS, 2))
    return out


def embed_in_window(motion, fps, window_s, n_frames, rng, rest_after_s=DEFAULTS['rest_after_s'],
                    jitter=DEFAULTS['jitter']):
    """A motion as the window sees it at the end of the stroke.

    Rest (the first hand held) before the motion, the motion, then rest (the last hand
    held) for a random time in ``rest_after_s``; the last ``window_s`` seconds are
    resampled to ``n_frames`` frames. A ``still`` motion longer than the window is
    simply cut to its last ``window_s``.

    Returns:
        flat row (n_frames * 84,).
    """
    motion = np.asarray(motion, dtype=np.float64)
    dt = 1.0 / fps
    n_after = int(round(rng.uniform(*rest_after_s) / dt))
    n_before = max(0, int(np.ceil(window_s / dt)) + 1 - len(motion) - n_after)
    before = np.repeat(motion[:1], n_before, axis=0)
    after = np.repeat(motion[-1:], n_after, axis=0)
    rest = np.concatenate([before, after]) if n_before + n_after else np.zeros((0,) + motion.shape[1:])
    if len(rest):
        rest = rest.copy()
        rest[:, :, :2] += rng.normal(0.0, jitter, size=(len(rest), HAND_LANDMARKS, 2))
    timeline = np.concatenate([rest[:n_before], motion, rest[n_before:]])
    stamps = np.arange(len(timeline)) * dt
    t = np.linspace(stamps[-1] - window_s, stamps[-1], n_frames)
    flat = timeline.reshape(len(timeline), HAND_LANDMARKS * VALUES_PER_LANDMARK)
    return resample_in_time(stamps, flat, t).ravel()


def generate_windows(recordings, samples_per_recording, rng, window_s, n_frames, **variation):
    """Motion dataset rows from recordings.

    Args:
        recordings: list of :class:`Recording`.
        samples_per_recording: generated windows per recording (>= 1).
        rng: numpy Generator.
        window_s, n_frames: the window (see ``sk_tracking.motion.MotionWindow``).
        variation: keyword arguments of :func:`generate_sample`.

    Returns:
        (rows (n, n_frames * 84), labels, groups): groups name the recording of each row.
    """
    if samples_per_recording < 1:
        raise MotionError('samples per recording must be >= 1, got %r' % (samples_per_recording,))
    rows, labels, groups = [], [], []
    for rec in recordings:
        for _ in range(samples_per_recording):
            sample = generate_sample(rec, rng, **variation)
            rows.append(embed_in_window(sample, rec.fps, window_s, n_frames, rng))
            labels.append(rec.label)
            groups.append(rec.name)
    return np.asarray(rows), labels, groups
