"""Window + model + trigger + action map, one call per frame; the node's parameters."""

import collections

from sk_tracking.learning.motion_features import MotionError
from sk_tracking.learning.probabilities import class_probabilities
from sk_tracking.motion.training import load_motion_bundle
from sk_tracking.motion.trigger import MotionTrigger
from sk_tracking.motion.window import HAND_CHOICES, MotionWindow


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
        action_map: an ``sk_tracking.core.actions.ActionMap`` or None.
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


MotionConfig = collections.namedtuple('MotionConfig', [
    'model', 'data_dir', 'allow_outside_data_dir', 'actions', 'hand', 'threshold', 'peak_frames',
    'refractory_s', 'settle_s', 'settle_speed_palms_per_s', 'peak_speed_palms_per_s', 'max_gap_s', 'source'])


def motion_config(lookup):
    """The motion detector node's parameters, validated.

    Parameters: ``model`` (motion bundle name or path, required), ``data_dir``
    (``~/.ros/sk_tracking``), ``allow_outside_data_dir`` (false), ``actions`` (YAML
    path, '' for none), ``hand`` (any, right_hand, left_hand), ``threshold`` (0.8),
    ``peak_frames`` (3), ``refractory_s`` (1.0), ``settle_s`` (0.3),
    ``settle_speed_palms_per_s`` (1.5), ``peak_speed_palms_per_s`` (4.0), ``max_gap_s``
    (0.3), ``source`` ('' for the model's name).

    Raises:
        sk_tracking.core.params.ParameterError: naming the first bad parameter.
    """
    from sk_tracking.data.project import DEFAULT_DATA_DIR, expand_data_dir
    from sk_tracking.core.params import ParameterError, Params, parse_enable, parse_float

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
    from sk_tracking.core.actions import action_map_parameter
    from sk_tracking.learning.bundle import BundleError
    from sk_tracking.core.params import ParameterError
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
