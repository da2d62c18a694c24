"""Dynamic gestures: whole hand motions recognised over a sliding window of frames.

Classes (:data:`MOTION_CLASSES`): ``swipe_left``, ``swipe_right``, ``swipe_up``,
``swipe_down``, ``circle_cw``, ``circle_ccw`` and ``still`` (no motion: the hand at rest,
drifting slowly, or changing its finger pose in place). Directions are the person's
own, like every side in this project: facing an unmirrored camera, ``swipe_left`` moves
the hand towards the image's right (+x), ``swipe_up`` towards the image's top (-y), and
``circle_cw`` is clockwise as the person sees it (counter-clockwise in the image). Only
the training data fixes these meanings; :mod:`sk_tracking.motion.augmentation` keeps the labels of
the recordings it is given.

Modules, all ROS-free (their public names are also importable from this package):

- ``window``: :class:`MotionWindow`, the newest ``window_s`` seconds of one hand's landmarks,
  resampled uniformly in time to ``n_frames`` frames. The sliding window is never
  cleared after a decision (the drone report cleared its buffer and so lost the motion
  it was recognising); it is cleared only when the hand is lost or time jumps back.
- ``dataset``: motion dataset rows: one row per window, the ``n_frames`` frames of 21 landmarks
  flattened frame after frame, in the project's CSV format (see :func:`save_motion_dataset`).
- :class:`MotionFeatures` (in :mod:`sk_tracking.learning.motion_features`, beside the other
  feature kinds): a scikit-learn transformer from such rows to features of the
  wrist and index-fingertip trajectories, normalised for position (the path's centroid),
  scale (the hand's palm length) and speed (resampled to ``n_points`` points equally
  spaced along the path, so how fast and with what pauses the path was drawn does not
  matter), plus a few whole-path numbers (net displacement, extent, path length, signed
  area for the turning direction). Feature kind ``motion`` of
  ``sk_tracking.learning.features.FEATURES``, so motions are trained by
  :func:`sk_tracking.learning.training.train` and saved as ordinary skops bundles.
- ``trigger``: :class:`MotionTrigger`, the firing rule, documented there.
- ``training``: :func:`train_motion`, :func:`load_motion_bundle`.
- ``recogniser``: :class:`MotionRecogniser`, window + bundle + trigger + action map, one call per frame.
- ``detector_config``: the motion detector node's declared parameters, its config and
  :func:`build_recogniser`.

Nothing here imports rospy.
"""

from sk_tracking.learning.motion_features import (DEFAULT_N_POINTS, FEATURE_KIND, FRAME_LAYOUT, HAND_LANDMARKS,
                                                 MIN_PALM, TRACKED, VALUES_PER_FRAME, MotionError, MotionFeatures,
                                                 motion_header, palm_length, resample_in_time)
from sk_tracking.motion.dataset import MOTION_FORMAT, load_motion_dataset, save_motion_dataset
from sk_tracking.motion.detector_config import MOTION_PARAMETERS, MotionConfig, build_recogniser, motion_config
from sk_tracking.motion.recogniser import MotionRecogniser, MotionResult
from sk_tracking.motion.training import load_motion_bundle, train_motion
from sk_tracking.motion.trigger import MotionTrigger, TriggerState
from sk_tracking.motion.window import (DEFAULT_N_FRAMES, DEFAULT_WINDOW_S, HAND_CHOICES, MOTION_CLASSES, STILL,
                                       MotionWindow, pick_hand)

__all__ = [
    'DEFAULT_N_FRAMES', 'DEFAULT_N_POINTS', 'DEFAULT_WINDOW_S', 'FEATURE_KIND', 'FRAME_LAYOUT', 'HAND_CHOICES',
    'HAND_LANDMARKS', 'MIN_PALM', 'MOTION_CLASSES', 'MOTION_FORMAT', 'MOTION_PARAMETERS', 'STILL', 'TRACKED', 'VALUES_PER_FRAME',
    'MotionConfig', 'MotionError', 'MotionFeatures', 'MotionRecogniser', 'MotionResult', 'MotionTrigger',
    'MotionWindow', 'TriggerState', 'build_recogniser', 'load_motion_bundle', 'load_motion_dataset',
    'motion_config', 'motion_header', 'palm_length', 'pick_hand', 'resample_in_time', 'save_motion_dataset',
    'train_motion',
]
