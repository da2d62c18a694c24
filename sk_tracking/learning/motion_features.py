"""Motion rows and their features: the row format of a window of hand frames, and
:class:`MotionFeatures`, the transformer from rows to trajectory features (feature kind
``motion`` of :data:`sk_tracking.learning.features.FEATURES`)."""

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_array, check_is_fitted

from sk_tracking.core.errors import DataError
from sk_tracking.perception.landmarks import Hand
from sk_tracking.perception.layout import PART_SIZES, VALUES_PER_LANDMARK, Layout


#: The feature kind name in ``sk_tracking.learning.features.FEATURES`` and in bundles.
FEATURE_KIND = 'motion'


DEFAULT_N_POINTS = 16


#: Landmarks whose trajectories the features follow.
TRACKED = (Hand.WRIST, Hand.INDEX_FINGER_TIP)

HAND_LANDMARKS = PART_SIZES['right_hand']
VALUES_PER_FRAME = HAND_LANDMARKS * VALUES_PER_LANDMARK

#: The per-frame layout of a motion row's frames. A motion dataset stores the tracked
#: hand in this slot whichever side it was (motion features do not depend on the side).
FRAME_LAYOUT = Layout(('right_hand',))


#: Palm lengths below this (normalised image units) are degenerate.
MIN_PALM = 1e-4


class MotionError(DataError):
    """Motion data or settings cannot be used. The message says why."""


def palm_length(hand):
    """Wrist to middle-finger knuckle distance in x, y (normalised image units).

    Args:
        hand: array (..., 21, >=2).
    """
    hand = np.asarray(hand, dtype=np.float64)
    return np.linalg.norm(hand[..., Hand.MIDDLE_FINGER_MCP, :2] - hand[..., Hand.WRIST, :2], axis=-1)


def resample_in_time(stamps, values, times):
    """Linear interpolation of rows ``values`` (n, k) at ``stamps`` onto ``times`` (m,) -> (m, k)."""
    stamps = np.asarray(stamps, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64)
    idx = np.clip(np.searchsorted(stamps, times, side='right') - 1, 0, len(stamps) - 2) if len(stamps) > 1 \
        else np.zeros(len(times), dtype=int)
    if len(stamps) == 1:
        return np.repeat(values, len(times), axis=0)
    t0, t1 = stamps[idx], stamps[idx + 1]
    w = np.clip((times - t0) / np.where(t1 > t0, t1 - t0, 1.0), 0.0, 1.0)[:, None]
    return values[idx] * (1.0 - w) + values[idx + 1] * w


def _path_features(xy, palm, n_points):
    """Features of one landmark's path (n_frames, 2) in palm units; see MotionFeatures."""
    c = (xy - xy.mean(axis=0)) / palm
    seg = np.linalg.norm(np.diff(c, axis=0), axis=1)
    cum = np.concatenate(([0.0], np.cumsum(seg)))
    total = cum[-1]
    if total > 1e-6:
        target = np.linspace(0.0, total, n_points)
        pts = np.column_stack([np.interp(target, cum, c[:, k]) for k in range(2)])
    else:
        pts = np.repeat(c[:1], n_points, axis=0)
    pts = pts - pts.mean(axis=0)
    x, y = pts[:, 0], pts[:, 1]
    # Shoelace area of the closed path; positive is clockwise in the image (y down).
    area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    n = len(c)
    tail = cum[-1] - cum[max(0, n - 1 - n // 5)]
    head = cum[min(n - 1, n // 5)]
    net = c[-1] - c[0]
    extent = c.max(axis=0) - c.min(axis=0)
    return np.concatenate((pts.ravel(), net, extent, [total, area, head, tail]))


class MotionFeatures(TransformerMixin, BaseEstimator):
    """Motion rows (windows of hand frames) -> trajectory features.

    For the wrist and the index fingertip: the path's x, y relative to its centroid and
    divided by the window's median palm length (position and scale), resampled to
    ``n_points`` points equally spaced along the path (speed: pauses and tempo vanish),
    then re-centred; and the net displacement, x and y extent, path length, signed
    enclosed area and the path length in the first and last fifth of the window, all in
    palm lengths. ``still`` has a short path; a swipe a long straight one; a circle a
    large signed area whose sign gives the direction.

    Args:
        parts: accepted for the trainer's ``make_features(kind, parts)`` call; a motion
            row is always one hand per frame.
        n_points: points per resampled path (>= 4).
    """

    def __init__(self, parts=None, n_points=DEFAULT_N_POINTS):
        self.parts = parts
        self.n_points = n_points

    def fit(self, X, y=None):
        """Checks that rows are whole frames of one hand.

        Raises:
            MotionError: when the width is not a multiple of 84 or holds under 4 frames.
        """
        del y
        X = check_array(X, dtype=np.float64)
        if X.shape[1] % VALUES_PER_FRAME or X.shape[1] // VALUES_PER_FRAME < 4:
            raise MotionError('a motion row holds n_frames x %d values (n_frames >= 4), got %d'
                              % (VALUES_PER_FRAME, X.shape[1]))
        if int(self.n_points) < 4:
            raise MotionError('n_points must be >= 4, got %r' % (self.n_points,))
        self.n_frames_ = X.shape[1] // VALUES_PER_FRAME
        self.n_features_in_ = X.shape[1]
        return self

    def transform(self, X):
        """Features of every row, float64 (n_rows, 2 * (2 * n_points + 9)).

        Raises:
            MotionError: when the width differs from the one seen in ``fit``.
        """
        check_is_fitted(self, 'n_frames_')
        X = check_array(X, dtype=np.float64)
        if X.shape[1] != self.n_features_in_:
            raise MotionError('MotionFeatures was fitted on windows of %d frames (%d values), got %d values'
                              % (self.n_frames_, self.n_features_in_, X.shape[1]))
        frames = X.reshape(len(X), self.n_frames_, HAND_LANDMARKS, VALUES_PER_LANDMARK)
        palms = np.maximum(np.median(palm_length(frames), axis=1), MIN_PALM)
        out = []
        for row, palm in zip(frames, palms):
            out.append(np.concatenate([_path_features(row[:, lm, :2], palm, int(self.n_points))
                                       for lm in TRACKED]))
        return np.asarray(out, dtype=np.float64).reshape(len(X), -1)


def motion_header(n_frames):
    """``class,x1,y1,z1,v1,...``: landmark ``f * 21 + k + 1`` is landmark k of frame f."""
    return ['class'] + _column_names(n_frames * HAND_LANDMARKS)


def _column_names(n_landmarks):
    names = []
    for i in range(1, n_landmarks + 1):
        names.extend(('x%d' % i, 'y%d' % i, 'z%d' % i, 'v%d' % i))
    return names
