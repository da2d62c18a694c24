"""Dynamic gestures: whole hand motions recognised over a sliding window of frames.

Classes (:data:`MOTION_CLASSES`): ``swipe_left``, ``swipe_right``, ``swipe_up``,
``swipe_down``, ``circle_cw``, ``circle_ccw`` and ``still`` (no motion: the hand at rest,
drifting slowly, or changing its finger pose in place). Directions are the person's
own, like every side in this project: facing an unmirrored camera, ``swipe_left`` moves
the hand towards the image's right (+x), ``swipe_up`` towards the image's top (-y), and
``circle_cw`` is clockwise as the person sees it (counter-clockwise in the image). Only
the training data fixes these meanings; :mod:`sk_tracking.augment` keeps the labels of
the recordings it is given.

Pieces, all ROS-free:

- :class:`MotionWindow`: the newest ``window_s`` seconds of one hand's landmarks,
  resampled uniformly in time to ``n_frames`` frames. The sliding window is never
  cleared after a decision (the drone report cleared its buffer and so lost the motion
  it was recognising); it is cleared only when the hand is lost or time jumps back.
- Motion dataset rows: one row per window, the ``n_frames`` frames of 21 landmarks
  flattened frame after frame, in the project's CSV format (see :func:`save_motion_dataset`).
- :class:`MotionFeatures`: a scikit-learn transformer from such rows to features of the
  wrist and index-fingertip trajectories, normalised for position (the path's centroid),
  scale (the hand's palm length) and speed (resampled to ``n_points`` points equally
  spaced along the path, so how fast and with what pauses the path was drawn does not
  matter), plus a few whole-path numbers (net displacement, extent, path length, signed
  area for the turning direction). Feature kind ``motion`` of
  ``sk_tracking.features.FEATURES``, so motions are trained by
  :func:`sk_tracking.training.train` and saved as ordinary skops bundles.
- :class:`MotionTrigger`: the firing rule, documented there.
- :class:`MotionRecogniser`: window + bundle + trigger + action map, one call per frame.

Nothing here imports rospy.
"""

import collections
import json
import math
import os

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_array, check_is_fitted

from sk_tracking.landmarks import Hand
from sk_tracking.layout import PART_SIZES, VALUES_PER_LANDMARK, Layout

MOTION_CLASSES = ('swipe_left', 'swipe_right', 'swipe_up', 'swipe_down', 'circle_cw', 'circle_ccw', 'still')
STILL = 'still'

#: The feature kind name in ``sk_tracking.features.FEATURES`` and in bundles.
FEATURE_KIND = 'motion'

#: Window defaults: 1.5 s holds a deliberate swipe or circle with rest around it.
DEFAULT_WINDOW_S = 1.5
DEFAULT_N_FRAMES = 30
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

#: Motion dataset metadata format.
MOTION_FORMAT = 1


class MotionError(ValueError):
    """Motion data or settings cannot be used. The message says why."""


def palm_length(hand):
    """Wrist to middle-finger knuckle distance in x, y (normalised image units).

    Args:
        hand: array (..., 21, >=2).
    """
    hand = np.asarray(hand, dtype=np.float64)
    return np.linalg.norm(hand[..., Hand.MIDDLE_FINGER_MCP, :2] - hand[..., Hand.WRIST, :2], axis=-1)


# --- the sliding window -----------------------------------------------------------------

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


# --- features ---------------------------------------------------------------------------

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


# --- motion datasets --------------------------------------------------------------------

def motion_header(n_frames):
    """``class,x1,y1,z1,v1,...``: landmark ``f * 21 + k + 1`` is landmark k of frame f."""
    return ['class'] + _column_names(n_frames * HAND_LANDMARKS)


def _column_names(n_landmarks):
    names = []
    for i in range(1, n_landmarks + 1):
        names.extend(('x%d' % i, 'y%d' % i, 'z%d' % i, 'v%d' % i))
    return names


def save_motion_dataset(csv_path, rows, labels, meta, groups=None, json_path=None):
    """Writes a motion dataset: the CSV and its metadata JSON beside it.

    The CSV is the project's format, one row per window: ``class`` then the window's
    ``n_frames`` frames of 21 hand landmarks (x, y, z, visibility), frame after frame,
    with the header ``class,x1,y1,z1,v1,...`` numbering landmarks across frames. The
    JSON (``NAME.json``) records ``kind: "motion"``, ``n_frames``, ``window_s``, the
    classes with their row counts and ``sources`` (name, first_row, n_rows: the rows
    generated from one recorded motion are one source, so splits can keep them apart).

    Args:
        csv_path: the CSV to write (its folder is created).
        rows: array (n_rows, n_frames * 84).
        labels: class name per row.
        meta: extra metadata (``window_s``, ``project``, ``generator`` ...).
        groups: source name per row (rows of one source must be contiguous), or None.
        json_path: the metadata file (default: beside ``csv_path``); the second path of
            ``sk_tracking.dataset.project_paths``, which puts it in the data directory
            when the CSV is a symlink to elsewhere.

    Returns:
        the metadata dict written.
    """
    import datetime
    rows = np.asarray(rows, dtype=np.float64)
    if rows.ndim != 2 or rows.shape[1] % VALUES_PER_FRAME:
        raise MotionError('motion rows must be (n, n_frames * %d), got %s' % (VALUES_PER_FRAME, rows.shape))
    n_frames = rows.shape[1] // VALUES_PER_FRAME
    labels = [str(c) for c in labels]
    import csv

    from sk_tracking.paths import atomic_write, atomic_write_text
    csv_existed = os.path.exists(csv_path)
    with atomic_write(csv_path, newline='') as f:  # whole or absent, never half a dataset
        writer = csv.writer(f)
        writer.writerow(motion_header(n_frames))
        for label, row in zip(labels, rows):
            writer.writerow([label] + ['%.6f' % v for v in row])
    sources = []
    if groups is not None:
        start = 0
        groups = list(groups)
        for i in range(1, len(groups) + 1):
            if i == len(groups) or groups[i] != groups[start]:
                sources.append({'name': str(groups[start]), 'first_row': start, 'n_rows': i - start,
                                'classes': dict(collections.Counter(labels[start:i]))})
                start = i
    now = datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ')
    doc = {'format': MOTION_FORMAT, 'kind': 'motion', 'parts': list(FRAME_LAYOUT.parts),
           'n_frames': n_frames, 'n_values': rows.shape[1],
           'classes': dict(sorted(collections.Counter(labels).items())), 'sources': sources,
           'created': now, 'updated': now}
    doc.update(meta)
    try:
        atomic_write_text(json_path or os.path.splitext(csv_path)[0] + '.json', json.dumps(doc, indent=2) + '\n')
    except Exception:
        if not csv_existed:
            os.remove(csv_path)  # a CSV without its metadata is not a motion dataset
        raise
    return doc


def load_motion_dataset(csv_path):
    """Reads a motion dataset into a ``Dataset`` the trainer can use.

    Read with the project's one dataset reader (:func:`sk_tracking.dataset.read_dataset`,
    which checks every row and the header against the metadata's ``n_frames``). The
    Dataset's layout is the per-frame :data:`FRAME_LAYOUT`; its X rows are whole windows
    (``n_frames * 84`` values), which :class:`MotionFeatures` reads.

    Raises:
        MotionError: on a missing file or metadata, metadata that is not a motion
            dataset's, a width that disagrees with ``n_frames``, or any bad row.
    """
    from sk_tracking import dataset as recorded
    meta_path = recorded.metadata_path(csv_path)
    if not os.path.isfile(csv_path):
        raise MotionError('%s: no such file' % csv_path)
    if not os.path.isfile(meta_path):
        raise MotionError('%s: a motion dataset needs its metadata %s' % (csv_path, meta_path))
    try:
        meta = recorded.read_metadata(meta_path)
        if meta.get('kind') != 'motion':
            raise MotionError('%s: not a motion dataset (metadata kind %r; write one with '
                              '"python -m sk_tracking augment")' % (csv_path, meta.get('kind')))
        dataset = recorded.read_dataset(csv_path)
    except recorded.DatasetError as exc:
        raise MotionError(str(exc)) from None
    return dataset._replace(layout=FRAME_LAYOUT)


def train_motion(csv_path, out, algorithms=('lr', 'rf'), test_size=0.3, random_state=1234, split='auto',
                 params=None):
    """Trains a motion classifier with the trainer's machinery and saves a bundle.

    Args:
        csv_path: a motion dataset (see :func:`save_motion_dataset`).
        out: the bundle path.
        algorithms: trainer algorithm names (``sk_tracking.training.ALGORITHMS``).
        test_size, random_state, split, params: see ``sk_tracking.training.train``.

    Returns:
        (TrainingResult, bundle path). The bundle's ``metrics.settings.motion`` holds
        ``window_s`` and ``n_frames``, which the live window must use.
    """
    from sk_tracking import training
    from sk_tracking.bundle import Bundle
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
    from sk_tracking import bundle as bundles
    loaded = bundles.load(model, data_dir, allow_outside)
    settings = (loaded.metrics.get('settings') or {}).get('motion')
    if loaded.features != FEATURE_KIND or not settings:
        raise MotionError('%s is not a motion model (features %r); train one with '
                          '"python -m sk_tracking train-motion"' % (loaded.path, loaded.features))
    return loaded, float(settings['window_s']), int(settings['n_frames'])


# --- the firing rule --------------------------------------------------------------------

TriggerState = collections.namedtuple('TriggerState', ['fired', 'name', 'probability', 'state'])
TriggerState.__doc__ = """What the trigger decided for one frame.

Attributes:
    fired: True on the one frame a motion fires.
    name: the fired class ('' when not firing).
    probability: its confidence (0 when not firing).
    state: 'settling', 'armed', 'refractory' (for logs and tests).
"""


class MotionTrigger:
    """When a motion fires: once per performed motion, at its most confident moment.

    The drone report's classifier read a buffer of frames and had two bad choices
    after each decision: clear the buffer (and lose the motion being performed, so the
    next decisions saw half motions and were wrong) or keep it (and decide again on
    every frame, firing the same motion many times). Here the window always slides and
    is never cleared; instead each frame's class probabilities go through this rule:

    1. **Armed only after settling.** The hand must be slow (wrist under
       ``settle_speed_palms_per_s``, averaged over ``settle_s``) for ``settle_s``
       seconds and the model must not be confident of any motion. A continuous wave or
       the start of a new stroke cannot fire until the hand has rested once.
    2. **Peak, at the end of a stroke.** While armed, frames whose best non-still class
       has probability >= ``threshold`` *and* where the hand is slowing (speed under
       ``peak_speed_palms_per_s``) are candidates: the end of a stroke, when the whole
       motion is in the window. Mid-circle, the first half looks like a curved swipe,
       but the hand is fast there, so it is not a candidate. The candidate with the
       highest probability wins; it fires once ``peak_frames`` frames pass without a
       higher one (the peak is confirmed), or the hand has settled.
    3. **Refractory period.** For ``refractory_s`` after firing nothing fires: the
       window still holds the motion and would otherwise fire it again as it slides
       out; then rule 1 applies again (settle, and the model no longer confident).

    ``still`` never fires. Slow drift stays below the threshold because the model is
    trained with drifting "still" windows and because rule 2 needs a confident motion.

    Args:
        threshold: lowest probability that can fire, in [0, 1].
        peak_frames: frames without a higher candidate that confirm a peak (>= 1).
        refractory_s: seconds after firing during which nothing fires (>= 0).
        settle_s: seconds the hand must stay slow before arming again (>= 0).
        settle_speed_palms_per_s: "slow", in palm lengths per second (> 0).
        peak_speed_palms_per_s: the hand speed under which a stroke is ending (> 0).
    """

    def __init__(self, threshold=0.8, peak_frames=3, refractory_s=1.0, settle_s=0.3,
                 settle_speed_palms_per_s=1.5, peak_speed_palms_per_s=4.0):
        self.threshold = float(threshold)
        self.peak_frames = int(peak_frames)
        self.refractory_s = float(refractory_s)
        self.settle_s = float(settle_s)
        self.settle_speed_palms_per_s = float(settle_speed_palms_per_s)
        self.peak_speed_palms_per_s = float(peak_speed_palms_per_s)
        self.reset()

    def reset(self):
        """Back to settling (hand lost, window restarted)."""
        self._armed = False
        self._slow_since_s = None
        self._refractory_until_s = -math.inf
        self._candidate = None  # (name, probability, frames since it was the best)

    def update(self, stamp_s, classes, probabilities, speed_palms_per_s):
        """One frame.

        Args:
            stamp_s: frame time, seconds.
            classes: class names, in ``probabilities`` order.
            probabilities: the model's probabilities for this window.
            speed_palms_per_s: the hand's speed (see ``MotionWindow.speed_palms_per_s``).

        Returns:
            a :class:`TriggerState`.
        """
        probabilities = np.asarray(probabilities, dtype=np.float64)
        best_name, best_p = '', 0.0
        for name, p in zip(classes, probabilities):
            if name != STILL and p > best_p:
                best_name, best_p = str(name), float(p)
        slow = speed_palms_per_s < self.settle_speed_palms_per_s
        if not slow:
            self._slow_since_s = None
        elif self._slow_since_s is None:
            self._slow_since_s = stamp_s
        settled = slow and stamp_s - self._slow_since_s >= self.settle_s

        if stamp_s < self._refractory_until_s:
            return TriggerState(False, '', 0.0, 'refractory')
        if not self._armed:
            if settled and best_p < self.threshold:
                self._armed = True
            else:
                return TriggerState(False, '', 0.0, 'settling')

        if best_p >= self.threshold and speed_palms_per_s < self.peak_speed_palms_per_s:
            if self._candidate is None or best_p > self._candidate[1]:
                self._candidate = (best_name, best_p, 0)
            else:
                self._candidate = (self._candidate[0], self._candidate[1], self._candidate[2] + 1)
        elif self._candidate is not None:
            self._candidate = (self._candidate[0], self._candidate[1], self._candidate[2] + 1)
        if self._candidate is not None and (self._candidate[2] >= self.peak_frames or settled):
            name, p, _ = self._candidate
            self._candidate = None
            self._armed = False
            self._refractory_until_s = stamp_s + self.refractory_s
            return TriggerState(True, name, p, 'refractory')
        return TriggerState(False, '', 0.0, 'armed')


# --- the recogniser ---------------------------------------------------------------------

MotionResult = collections.namedtuple('MotionResult', ['name', 'probability', 'action', 'hand_seen', 'state'])
MotionResult.__doc__ = """One frame's outcome.

Attributes:
    name: the fired motion ('' on every other frame).
    probability: its confidence (0 otherwise).
    action: its mapped action ('' when unmapped, below the map's threshold, or no fire).
    hand_seen: False when the frame had no usable hand (the node publishes an empty Gesture).
    state: the trigger's state, or 'no hand' / 'filling'.
"""


class MotionRecogniser:
    """Frames in, fired motions out: a window, a motion model, a trigger and an action map.

    Args:
        model: a fitted motion pipeline (``MotionFeatures`` first) with ``classes_``.
        window: a :class:`MotionWindow` with the model's ``window_s`` and ``n_frames``.
        trigger: a :class:`MotionTrigger`.
        action_map: an ``sk_tracking.actions.ActionMap`` or None.
        speed_span_s: span of the speed estimate, seconds.
    """

    def __init__(self, model, window, trigger, action_map=None, speed_span_s=0.2):
        self.model = model
        self.window = window
        self.trigger = trigger
        self.action_map = action_map
        self.speed_span_s = float(speed_span_s)
        self.classes = [str(c) for c in model.classes_]

    def update(self, stamp_s, hand):
        """One frame of the tracked hand.

        Args:
            stamp_s: frame time, seconds.
            hand: (21, 4) landmarks, or None when the hand is not seen.

        Returns:
            a :class:`MotionResult`.
        """
        from sk_tracking.detection import class_probabilities
        if hand is None:
            self.window.clear()
            self.trigger.reset()
            return MotionResult('', 0.0, '', False, 'no hand')
        self.window.add(stamp_s, hand)
        row = self.window.row()
        if row is None:
            self.trigger.reset()
            return MotionResult('', 0.0, '', True, 'filling')
        probabilities = class_probabilities(self.model, row.reshape(1, -1))[0]
        speed = self.window.speed_palms_per_s(self.speed_span_s)
        decision = self.trigger.update(stamp_s, self.classes, probabilities, speed)
        action = ''
        if decision.fired and self.action_map is not None:
            action = self.action_map.lookup(decision.name, decision.probability)
        return MotionResult(decision.name, decision.probability, action, True, decision.state)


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


MotionConfig = collections.namedtuple('MotionConfig', [
    'model', 'data_dir', 'allow_outside_data_dir', 'actions', 'hand', 'threshold', 'peak_frames',
    'refractory_s', 'settle_s', 'settle_speed_palms_per_s', 'peak_speed_palms_per_s', 'max_gap_s', 'source'])

HAND_CHOICES = ('any', 'right_hand', 'left_hand')


def motion_config(lookup):
    """The motion detector node's parameters, validated.

    Parameters: ``model`` (motion bundle name or path, required), ``data_dir``
    (``~/.ros/sk_tracking``), ``allow_outside_data_dir`` (false), ``actions`` (YAML
    path, '' for none), ``hand`` (any, right_hand, left_hand), ``threshold`` (0.8),
    ``peak_frames`` (3), ``refractory_s`` (1.0), ``settle_s`` (0.3),
    ``settle_speed_palms_per_s`` (1.5), ``peak_speed_palms_per_s`` (4.0), ``max_gap_s``
    (0.3), ``source`` ('' for the model's name).

    Raises:
        sk_tracking.params.ParameterError: naming the first bad parameter.
    """
    from sk_tracking.dataset import DEFAULT_DATA_DIR, expand_data_dir
    from sk_tracking.params import ParameterError, Params, parse_enable, parse_float

    params = Params(lookup)
    get, text = params.raw, params.text

    model = text('model')
    if not model:
        raise ParameterError('parameter model is required: a motion bundle name in <data_dir>/models or a path')
    hand = text('hand', 'any')
    if hand not in HAND_CHOICES:
        raise ParameterError('parameter hand must be one of %s, got %r' % (', '.join(HAND_CHOICES), hand))
    peak_frames = get('peak_frames', 3)
    if isinstance(peak_frames, bool) or not isinstance(peak_frames, int) or peak_frames < 1:
        raise ParameterError('parameter peak_frames must be a whole number >= 1, got %r' % (peak_frames,))
    return MotionConfig(
        model=model, data_dir=expand_data_dir(text('data_dir', DEFAULT_DATA_DIR) or DEFAULT_DATA_DIR),
        allow_outside_data_dir=parse_enable(get('allow_outside_data_dir', False), 'allow_outside_data_dir'),
        actions=text('actions'), hand=hand,
        threshold=parse_float(get('threshold', 0.8), 'threshold', 0.0, 1.0),
        peak_frames=peak_frames,
        refractory_s=parse_float(get('refractory_s', 1.0), 'refractory_s', 0.0, 60.0),
        settle_s=parse_float(get('settle_s', 0.3), 'settle_s', 0.0, 10.0),
        settle_speed_palms_per_s=parse_float(get('settle_speed_palms_per_s', 1.5), 'settle_speed_palms_per_s',
                                             1e-6, 100.0),
        peak_speed_palms_per_s=parse_float(get('peak_speed_palms_per_s', 4.0), 'peak_speed_palms_per_s',
                                           1e-6, 100.0),
        max_gap_s=parse_float(get('max_gap_s', 0.3), 'max_gap_s', 1e-3, 10.0),
        source=text('source'))


def build_recogniser(config):
    """Loads the bundle and the action map of a :class:`MotionConfig` into a recogniser.

    Raises:
        ParameterError: naming ``model`` or ``actions``.
    """
    from sk_tracking.actions import action_map_parameter
    from sk_tracking.bundle import BundleError
    from sk_tracking.params import ParameterError
    try:
        bundle, window_s, n_frames = load_motion_bundle(config.model, config.data_dir,
                                                        config.allow_outside_data_dir)
    except (BundleError, MotionError) as exc:
        raise ParameterError('parameter model: %s' % exc) from None
    action_map = action_map_parameter(config.actions)
    window = MotionWindow(window_s, n_frames, config.max_gap_s)
    trigger = MotionTrigger(config.threshold, config.peak_frames, config.refractory_s, config.settle_s,
                            config.settle_speed_palms_per_s, config.peak_speed_palms_per_s)
    return bundle, MotionRecogniser(bundle.model, window, trigger, action_map)
