"""Performed motions for the motion tests: a hand's landmarks moved along a path.

Everything here is synthetic *motion*: the path (swipe, circle, rest, drift), its speed
profile and the jitter are made up. The hand *shape* moved along it is either
:func:`synthetic_hand` (made up too) or real landmarks given by the caller (MediaPipe's
on a real photo or video frame, see ``motion_media.py``).

Directions are the person's own, facing an unmirrored camera (``sk_tracking.motion``):
``swipe_left`` moves towards the image's +x, ``swipe_up`` towards -y, ``circle_cw`` is
clockwise for the person, so top -> image left -> bottom -> image right on screen.
"""

import math

import numpy as np

from sk_tracking.motion import MOTION_CLASSES, palm_length
from sk_tracking.perception.landmarks import Hand

MOVING = tuple(c for c in MOTION_CLASSES if c != 'still')


def synthetic_hand(palm=0.08):
    """A made-up open hand (21, 4): wrist at the origin, fingers up, palm length ``palm``."""
    hand = np.zeros((21, 4))
    hand[:, 3] = 1.0
    hand[Hand.WRIST, :2] = (0.0, 0.0)
    fingers = [(Hand.THUMB_CMC, -0.45), (Hand.INDEX_FINGER_MCP, -0.25), (Hand.MIDDLE_FINGER_MCP, 0.0),
               (Hand.RING_FINGER_MCP, 0.22), (Hand.PINKY_MCP, 0.42)]
    for base, dx in fingers:
        for j in range(4):
            hand[base + j, 0] = dx * (1.0 + 0.1 * j) if base != Hand.THUMB_CMC else dx - 0.15 * j
            hand[base + j, 1] = -(1.0 + 0.3 * j) if base != Hand.THUMB_CMC else -(0.4 + 0.2 * j)
    hand[:, :2] *= palm
    return hand


def centred(hand):
    """``hand`` with its wrist at the origin (x, y), keeping z and visibility."""
    out = np.array(hand, dtype=np.float64, copy=True)
    out[:, :2] -= out[Hand.WRIST, :2]
    return out


def path(kind, n, amplitude):
    """Offsets (n, 2) in image units of the wrist for a motion ``kind`` over n frames."""
    t = np.linspace(0.0, 1.0, n)
    s = 3 * t ** 2 - 2 * t ** 3  # a stroke starts and ends at rest
    zero = np.zeros(n)
    if kind == 'swipe_left':
        return np.column_stack((amplitude * s, zero))
    if kind == 'swipe_right':
        return np.column_stack((-amplitude * s, zero))
    if kind == 'swipe_up':
        return np.column_stack((zero, -amplitude * s))
    if kind == 'swipe_down':
        return np.column_stack((zero, amplitude * s))
    if kind in ('circle_cw', 'circle_ccw'):
        r = amplitude / 2.0
        phi = 2 * math.pi * s
        sign = -1.0 if kind == 'circle_cw' else 1.0
        # Start at the top of the circle; the offsets start at zero.
        return np.column_stack((sign * r * np.sin(phi), r - r * np.cos(phi)))
    if kind == 'still':
        return np.column_stack((zero, zero))
    raise ValueError(kind)


def perform(kind, hand, start_xy, fps=30.0, duration_s=0.7, amplitude_palms=3.5, rng=None,
            jitter=0.002, drift_palms_per_s=(0.0, 0.0), tremor_frames=None):
    """Frames (n, 21, 4) of ``hand`` performing ``kind``.

    Args:
        hand: (21, 4) landmarks; its shape is kept, its wrist put on the path.
        start_xy: where the wrist starts (normalised image units).
        amplitude_palms: swipe length or circle diameter in palm lengths.
        drift_palms_per_s: (vx, vy) added drift, palm lengths per second.
        tremor_frames: optional (k, 21, 4) real frames cycled through instead of one
            fixed hand shape (real finger motion and detector jitter).
    """
    rng = rng if rng is not None else np.random.default_rng(0)
    n = max(4, int(round(duration_s * fps)))
    palm = float(palm_length(hand))
    offsets = path(kind, n, amplitude_palms * palm)
    offsets = offsets + np.arange(n)[:, None] / fps * np.asarray(drift_palms_per_s) * palm
    base = centred(hand)
    frames = np.repeat(base[None], n, axis=0)
    if tremor_frames is not None:
        shapes = np.asarray([centred(f) for f in tremor_frames])
        frames = shapes[np.arange(n) % len(shapes)].copy()
    frames[:, :, :2] += (np.asarray(start_xy) + offsets)[:, None, :]
    frames[:, :, :2] += rng.normal(0.0, jitter, size=(n, 21, 2))
    return frames


def sequence(kinds, hand, fps=30.0, rest_s=1.0, rng=None, start_xy=(0.45, 0.5), duration_s=0.7,
             amplitude_palms=3.5, jitter=0.002, return_palms_per_s=0.0, tremor_frames=None, lead_s=2.0):
    """A take: rest for ``lead_s`` (the window fills), then each motion of ``kinds``
    followed by ``rest_s`` of rest.

    With ``return_palms_per_s`` > 0 the hand drifts back to the start after each
    motion's rest at that speed (as people bring the hand back), then rests again.

    Returns:
        (frames (n, 21, 4), stamps (n,) seconds, spans): spans lists (kind, first frame,
        last frame) of each motion.
    """
    rng = rng if rng is not None else np.random.default_rng(0)
    palm = float(palm_length(hand))
    start = np.asarray(start_xy, dtype=np.float64)
    kw = dict(rng=rng, jitter=jitter, tremor_frames=tremor_frames)
    chunks = [perform('still', hand, start, fps, lead_s, **kw)]
    spans = []
    at = len(chunks[0])

    def add(chunk):
        chunks.append(chunk)
        return len(chunk)
    for kind in kinds:
        m = perform(kind, hand, start, fps, duration_s, amplitude_palms, **kw)
        spans.append((kind, at, at + len(m) - 1))
        at += add(m)
        end = m[-1, Hand.WRIST, :2]
        at += add(perform('still', hand, end, fps, rest_s, **kw))
        distance = float(np.linalg.norm(start - end)) / palm
        if return_palms_per_s > 0 and distance > 0.2:
            back_s = distance / return_palms_per_s
            velocity = (start - end) / palm / back_s
            at += add(perform('still', hand, end, fps, back_s, drift_palms_per_s=tuple(velocity), **kw))
            at += add(perform('still', hand, start, fps, rest_s, **kw))
        else:
            start = end
    frames = np.concatenate(chunks)
    return frames, np.arange(len(frames)) / fps, spans
