"""The sliding window of one hand's frames, the motion classes, and which hand to follow."""

import collections
import math

import numpy as np

from sk_tracking.learning.motion_features import (HAND_LANDMARKS, MIN_PALM, MotionError, palm_length,
                                                  resample_in_time)
from sk_tracking.perception.landmarks import Hand
from sk_tracking.perception.layout import VALUES_PER_LANDMARK


MOTION_CLASSES = ('swipe_left', 'swipe_right', 'swipe_up', 'swipe_down', 'circle_cw', 'circle_ccw', 'still')
STILL = 'still'


#: Window defaults: 1.5 s holds a deliberate swipe or circle with rest around it.
DEFAULT_WINDOW_S = 1.5
DEFAULT_N_FRAMES = 30


class MotionWindow:
    """The newest ``window_s`` seconds of one hand, resampled to ``n_frames`` frames.

    Args:
        window_s: window length, seconds (> 0).
        n_frames: frames of a resampled window (>= 4).
        max_gap_s: a gap between frames longer than this (seconds) restarts the window,
            so a hand lost for a moment does not join two unrelated paths.
    """

    def __init__(self, window_s=DEFAULT_WINDOW_S, n_frames=DEFAULT_N_FRAMES, max_gap_s=0.3):
        if not window_s > 0:
            raise MotionError('window_s must be > 0, got %r' % (window_s,))
        if int(n_frames) < 4:
            raise MotionError('n_frames must be >= 4, got %r' % (n_frames,))
        self.window_s = float(window_s)
        self.n_frames = int(n_frames)
        self.max_gap_s = float(max_gap_s)
        self._stamps = collections.deque()
        self._hands = collections.deque()

    def clear(self):
        """Forgets every frame."""
        self._stamps.clear()
        self._hands.clear()

    def add(self, stamp_s, hand):
        """Adds a frame.

        Args:
            stamp_s: the frame's time, seconds. A stamp not after the newest one, or
                after a gap longer than ``max_gap_s``, restarts the window.
            hand: (21, 4) array of the hand's landmarks (normalised x, y).
        """
        hand = np.asarray(hand, dtype=np.float64).reshape(HAND_LANDMARKS, VALUES_PER_LANDMARK)
        if self._stamps and not 0.0 < stamp_s - self._stamps[-1] <= self.max_gap_s:
            self.clear()
        self._stamps.append(float(stamp_s))
        self._hands.append(hand)
        # Keep one frame older than the window so the window's start can be interpolated.
        while len(self._stamps) > 2 and self._stamps[1] <= stamp_s - self.window_s:
            self._stamps.popleft()
            self._hands.popleft()

    @property
    def ready(self):
        """True when the frames span the whole window."""
        return bool(self._stamps) and self._stamps[-1] - self._stamps[0] >= self.window_s - 1e-9

    def speed_palms_per_s(self, span_s):
        """Mean speed of the wrist over the last ``span_s`` seconds, in palm lengths per second.

        Averaging over a span instead of frame to frame keeps MediaPipe's jitter from
        looking like motion. Returns inf when fewer than two frames cover the span.
        """
        if len(self._stamps) < 2:
            return math.inf
        t_now = self._stamps[-1]
        i = len(self._stamps) - 1
        while i > 0 and self._stamps[i - 1] >= t_now - span_s - 1e-9:
            i -= 1
        if i == len(self._stamps) - 1 or t_now - self._stamps[i] < 0.5 * span_s:
            return math.inf
        a, b = self._hands[i], self._hands[-1]
        palm = max(float(np.median([palm_length(a), palm_length(b)])), MIN_PALM)
        dist = float(np.linalg.norm(b[Hand.WRIST, :2] - a[Hand.WRIST, :2]))
        return dist / palm / (t_now - self._stamps[i])

    def row(self):
        """The window as one flat motion row (``n_frames * 84`` values), or None if not ready."""
        if not self.ready:
            return None
        stamps = np.asarray(self._stamps)
        hands = np.asarray(self._hands).reshape(len(stamps), -1)
        t = np.linspace(stamps[-1] - self.window_s, stamps[-1], self.n_frames)
        return resample_in_time(stamps, hands, t).ravel()


HAND_CHOICES = ('any', 'right_hand', 'left_hand')


def pick_hand(landmarks, hand='any'):
    """The tracked hand of a frame: ``right_hand``, ``left_hand``, or ``any`` (right first).

    Args:
        landmarks: dict part -> (21, 4) array or None (``Layout.unpack``).

    Returns:
        (21, 4) array or None.
    """
    sides = ('right_hand', 'left_hand') if hand == 'any' else (hand,)
    for side in sides:
        arr = landmarks.get(side)
        if arr is not None and np.any(arr != 0.0) and palm_length(arr) > MIN_PALM:
            return arr
    return None
