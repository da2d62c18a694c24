"""The motion detector node's parameters, declared once (:data:`MOTION_PARAMETERS`), its
configuration, and the recogniser built from it."""

import collections
from typing import Any, Callable, Tuple

from sk_tracking.core.actions import action_map_parameter
from sk_tracking.core.declarations import REQUIRED, Declaration, Parameter
from sk_tracking.core.params import ParameterError
from sk_tracking.data.parameters import DATA_DIR_PARAMETER
from sk_tracking.data.project import expand_data_dir
from sk_tracking.learning.bundle import BundleError
from sk_tracking.learning.motion_features import MotionError
from sk_tracking.motion.recogniser import MotionRecogniser
from sk_tracking.motion.training import load_motion_bundle
from sk_tracking.motion.trigger import MotionTrigger
from sk_tracking.motion.window import HAND_CHOICES, MotionWindow

#: The unit of the trigger's speeds: palm lengths (wrist to middle-finger base) per second.
PALMS_PER_S = 'palms/s'

MOTION_PARAMETERS = Declaration('motion_detector.py', [
    Parameter('model', 'text', REQUIRED, 'a motion bundle name in <data_dir>/models or a path'),
    DATA_DIR_PARAMETER,
    Parameter('allow_outside_data_dir', 'flag', False, 'a model path may resolve outside data_dir'),
    Parameter('actions', 'text', '', 'the action-map YAML ("": no actions)'),
    Parameter('hand', 'text', 'any', 'the hand followed', choices=tuple(HAND_CHOICES)),
    Parameter('threshold', 'number', 0.8, 'the lowest probability that can fire', minimum=0.0, maximum=1.0),
    Parameter('peak_frames', 'integer', 3, 'frames without a higher candidate that confirm a peak', minimum=1),
    Parameter('refractory_s', 'number', 1.0, 'nothing fires for this long after a fire', minimum=0.0, maximum=60.0,
              unit='s'),
    Parameter('settle_s', 'number', 0.3, 'the hand must stay slow this long before the trigger arms again', minimum=0.0,
              maximum=10.0, unit='s'),
    Parameter('settle_speed_palms_per_s', 'number', 1.5, 'the wrist speed under which the hand is slow (settled)',
              minimum=1e-6, maximum=100.0, unit=PALMS_PER_S),
    Parameter('peak_speed_palms_per_s', 'number', 4.0, 'the hand speed under which a stroke is ending (a peak may fire)',
              minimum=1e-6, maximum=100.0, unit=PALMS_PER_S),
    Parameter('max_gap_s', 'number', 0.3, 'a longer gap between frames clears the window',
              minimum=1e-3, maximum=10.0, unit='s'),
    Parameter('source', 'text', '', 'the Gesture source field ("": the model\'s name)'),
], 'recognises hand motions over a sliding window and publishes one Gesture per motion')

MotionConfig = collections.namedtuple('MotionConfig', [
    'model', 'data_dir', 'allow_outside_data_dir', 'actions', 'hand', 'threshold', 'peak_frames',
    'refractory_s', 'settle_s', 'settle_speed_palms_per_s', 'peak_speed_palms_per_s', 'max_gap_s', 'source'])


def motion_config(lookup: Callable) -> MotionConfig:
    """The motion detector node's parameters (:data:`MOTION_PARAMETERS`), validated;
    ``data_dir`` expanded here, at run time.

    Raises:
        sk_tracking.core.params.ParameterError: naming the first bad parameter.
    """
    v = MOTION_PARAMETERS.read(lookup)
    return MotionConfig(**dict(v, data_dir=expand_data_dir(v.data_dir)))


def build_recogniser(config: MotionConfig) -> Tuple[Any, MotionRecogniser]:
    """Loads the bundle and the action map of a :class:`MotionConfig` into a recogniser.

    Returns:
        (bundle, :class:`MotionRecogniser`).

    Raises:
        ParameterError: naming ``model`` or ``actions``.
    """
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
