"""Live classification of landmark frames with a trained bundle, without ROS.

Per frame: the model's top class and its probability; the class is accepted when the
probability reaches the class's threshold (the original project: 0.7, and 0.6 for one
class); it is reported once the same class has been accepted for ``smoothing_frames``
frames in a row. A frame missing a part the model needs reports an empty name, so
consumers can tell "nothing recognised" from a stale gesture; so does a frame in which
nobody was found (no part of the model a detection, or a part with every landmark in
one point: :meth:`sk_tracking.perception.layout.Layout.frame_problems`), whatever the
bundle's metadata or the ``required_parts`` parameter say. "Nobody" is never a class.

RidgeClassifier has no ``predict_proba``; its "probability" here is the softmax of its
``decision_function``. That is a monotone score in [0, 1], not a calibrated probability:
with one-vs-rest targets of ±1 a clean three-class answer scores about 0.79.
"""

import collections

import numpy as np
from scipy.special import softmax

from sk_tracking.core.health import OK, WARN, Status, format_age
from sk_tracking.core.params import ParameterError, parse_float
from sk_tracking.core.tuning import Tunable, TuningError, check_names, finite_number, whole_number

#: The original project's probability threshold for every class but one.
DEFAULT_THRESHOLD = 0.7

#: The most smoothing frames live tuning offers (unless the node started with more):
#: about 3 s at 30 frames/s, past which a gesture reaches the robot too late to steer it.
MAX_TUNED_SMOOTHING_FRAMES = 100

#: What the detector's live tuning changes.
TUNABLE = ('threshold', 'smoothing_frames')


def class_probabilities(model, X):
    """Per-class probabilities of rows ``X``, columns in ``model.classes_`` order.

    Uses ``predict_proba`` where the model has it, else the softmax of
    ``decision_function`` (for a binary model, of ``[-d/2, d/2]``, i.e. the logistic of d).
    """
    if hasattr(model, 'predict_proba'):
        return model.predict_proba(X)
    scores = np.asarray(model.decision_function(X), dtype=np.float64)
    if scores.ndim == 1:
        scores = np.column_stack((-scores / 2.0, scores / 2.0))
    return softmax(scores, axis=1)


def top_classes(model, X):
    """(names, probabilities): the most probable class of each row and its probability."""
    probs = class_probabilities(model, X)
    best = probs.argmax(axis=1)
    classes = np.asarray([str(c) for c in model.classes_])
    return classes[best], probs[np.arange(len(best)), best]


def parse_thresholds(value, classes, name='thresholds'):
    """Per-class thresholds from a parameter value.

    Args:
        value: dict class -> probability in [0, 1] (a YAML/ROS dict), a string
            ``"RIGHT:0.6,GO:0.8"``, or None / "" / {} for none.
        classes: the model's classes; every key must be one of them.
        name: the parameter name for messages.

    Raises:
        ParameterError: naming the parameter, on an unknown class or a bad number.
    """
    if value in (None, '', {}):
        return {}
    if isinstance(value, str):
        pairs = {}
        for item in value.split(','):
            if not item.strip():
                continue
            key, sep, number = item.partition(':')
            if not sep:
                raise ParameterError('parameter %s: expected CLASS:PROBABILITY, got %r' % (name, item.strip()))
            pairs[key.strip()] = number.strip()
        value = pairs
    if not isinstance(value, dict):
        raise ParameterError('parameter %s must be a dict class -> probability, got %r' % (name, value))
    out = {}
    for key, number in value.items():
        key = str(key)
        if key not in classes:
            raise ParameterError('parameter %s: %r is not a class of the model (%s)'
                                 % (name, key, ', '.join(classes)))
        out[key] = parse_float(number, '%s/%s' % (name, key), 0.0, 1.0)
    return out


class Smoother:
    """Reports a class only after it was accepted for ``frames`` consecutive frames.

    Args:
        frames: consecutive frames needed (1 reports every accepted frame).
    """

    def __init__(self, frames=1):
        if int(frames) != frames or frames < 1:
            raise ValueError('smoothing frames must be a whole number >= 1, got %r' % (frames,))
        self.frames = int(frames)
        self._name = ''
        self._count = 0

    @property
    def count(self):
        """Consecutive frames the current class has been accepted."""
        return self._count

    def reset(self):
        self._name, self._count = '', 0

    def update(self, name):
        """Feeds one frame's accepted class ('' for none) and returns the stable class or ''."""
        if not name:
            self.reset()
            return ''
        if name == self._name:
            self._count += 1
        else:
            self._name, self._count = name, 1
        return name if self._count >= self.frames else ''


FrameResult = collections.namedtuple('FrameResult', [
    'name', 'probability', 'action', 'top_name', 'top_probability', 'reason'])
FrameResult.__doc__ = """What the detector makes of one frame.

Attributes:
    name: the reported class, '' when nothing is recognised.
    probability: the probability of ``name`` (0.0 when ``name`` is '').
    action: the mapped robot action, '' for none.
    top_name, top_probability: the model's raw answer for this frame ('' and 0.0 when
        it could not run), for overlays and debugging.
    reason: why ``name`` is empty ('missing pose', 'degenerate pose', 'nobody found',
        'below threshold 0.70', 'smoothing 1/3'), '' when it is not.
"""


class Detector:
    """Classifies frames with a bundle and applies thresholds, smoothing and actions.

    Args:
        bundle: a loaded ``sk_tracking.learning.bundle.Bundle``.
        thresholds: dict class -> minimum probability, overriding ``default_threshold``.
        default_threshold: minimum probability for other classes, in [0, 1].
        smoothing_frames: consecutive frames a class must hold before it is reported.
        action_map: an ``sk_tracking.core.actions.ActionMap`` (or anything with
            ``lookup(name, probability)``), or None for no actions.
        required_parts: parts a frame must have present; the bundle's own (parts present
            in every training row) when None. A frame holding nobody gets no class
            whatever these are.

    Raises:
        ValueError: on a threshold outside [0, 1], bad smoothing frames, an unknown
            class in ``thresholds`` or a required part the model does not read.
    """

    def __init__(self, bundle, thresholds=None, default_threshold=DEFAULT_THRESHOLD, smoothing_frames=1,
                 action_map=None, required_parts=None):
        self.bundle = bundle
        self.thresholds = dict(thresholds or {})
        unknown = [c for c in self.thresholds if c not in bundle.classes]
        if unknown:
            raise ValueError('thresholds for unknown classes %s (the model has %s)'
                             % (', '.join(unknown), ', '.join(bundle.classes)))
        for c, t in list(self.thresholds.items()) + [('default', default_threshold)]:
            if not 0.0 <= float(t) <= 1.0:
                raise ValueError('threshold for %s must be within [0, 1], got %r' % (c, t))
        self.default_threshold = float(default_threshold)
        self.smoother = Smoother(smoothing_frames)
        self._start_frames = self.smoother.frames
        self.action_map = action_map
        parts = bundle.required_parts if required_parts is None else tuple(required_parts)
        extra = [p for p in parts if p not in bundle.layout.parts]
        if extra:
            raise ValueError('required part %s is not read by the model (%s)'
                             % (', '.join(extra), ','.join(bundle.layout.parts)))
        self.required_parts = tuple(parts)
        self._checked_layouts = set()

    def threshold(self, name):
        """The minimum probability at which ``name`` is accepted."""
        return self.thresholds.get(name, self.default_threshold)

    def tunables(self):
        """What :meth:`tune` changes, as :class:`sk_tracking.core.tuning.Tunable` values."""
        return [Tunable('threshold', 'double', self.default_threshold, 0.0, 1.0,
                        'minimum probability of classes without their own threshold'),
                Tunable('smoothing_frames', 'int', self.smoother.frames, 1,
                        max(MAX_TUNED_SMOOTHING_FRAMES, self._start_frames),
                        'consecutive frames a class must hold before it is published')]

    def tune(self, **changes):
        """Changes the default threshold and the smoothing while it runs.

        ``threshold`` applies to every class without its own entry in ``thresholds``;
        ``smoothing_frames`` counts the frames the current class already held (a lower
        value can publish it at the next frame). The caller serialises this with
        :meth:`update` (the node holds its lock).

        Args:
            changes: ``threshold`` (a probability in [0, 1]) and/or ``smoothing_frames``
                (a whole number in [1, the tunables' maximum]).

        Returns:
            dict: both settings as they are in force after the call.

        Raises:
            TuningError: an unknown name, or a value out of range, NaN or infinite:
                nothing is changed.
        """
        check_names(changes, TUNABLE)
        threshold, frames = self.default_threshold, self.smoother.frames
        if 'threshold' in changes:
            threshold = finite_number('threshold', changes['threshold'])
            if not 0.0 <= threshold <= 1.0:
                raise TuningError('threshold must be within [0, 1], got %g' % threshold)
        if 'smoothing_frames' in changes:
            frames = whole_number('smoothing_frames', changes['smoothing_frames'], 1,
                                  max(MAX_TUNED_SMOOTHING_FRAMES, self._start_frames))
        self.default_threshold, self.smoother.frames = threshold, frames
        return {'threshold': threshold, 'smoothing_frames': frames}

    def check_layout(self, layout):
        """Raises ``bundle.LayoutMismatchError`` when ``layout`` lacks a part the model reads."""
        if layout not in self._checked_layouts:
            self.bundle.check_layout(layout)
            self._checked_layouts.add(layout)

    def reset(self):
        """Forgets the smoothing history (e.g. after a gap in the input)."""
        self.smoother.reset()

    def update(self, layout, landmarks):
        """Classifies one frame.

        Args:
            layout: the frame's Layout (as ``HolisticReader.read`` returns it).
            landmarks: dict part -> (n, 4) array, or None for an absent part.

        Returns:
            a :class:`FrameResult`.

        Raises:
            LayoutMismatchError: when the frame's layout lacks a part the model reads.
        """
        self.check_layout(layout)
        row, present = self.bundle.layout.pack({p: landmarks.get(p) for p in self.bundle.layout.parts})
        problem = self.bundle.layout.frame_problems(row, present, self.required_parts)
        if problem:  # nobody (or not the parts the model needs): never a class
            self.smoother.reset()
            return FrameResult('', 0.0, '', '', 0.0, problem)
        names, probs = top_classes(self.bundle.model, row[None])
        top, prob = str(names[0]), float(probs[0])
        accepted = top if prob >= self.threshold(top) else ''
        name = self.smoother.update(accepted)
        if not accepted:
            reason = 'below threshold %.2f' % self.threshold(top)
        elif not name:
            reason = 'smoothing %d/%d' % (self.smoother.count, self.smoother.frames)
        else:
            reason = ''
        if not name:
            return FrameResult('', 0.0, '', top, prob, reason)
        action = self.action_map.lookup(name, prob) if self.action_map is not None else ''
        return FrameResult(name, prob, action, top, prob, '')


def detector_status(detector, inputs, gestures, dropped, last, input_timeout_s):
    """The detector node's health (:class:`sk_tracking.core.health.Status`) for /diagnostics.

    OK while landmarks arrive; WARN when none came for ``input_timeout_s`` (or none yet):
    the perception node is gone or stalled.

    Args:
        detector: the :class:`Detector` (its settings in force).
        inputs, gestures: ``sk_tracking.core.health.EventRate`` of the Holistic messages
            taken and the Gesture messages published.
        dropped: how many Holistic messages were dropped (malformed, wrong layout).
        last: the newest :class:`FrameResult`, or None.
        input_timeout_s: silence on the input that counts as a fault, s.
    """
    age_s = inputs.age_s()
    if age_s is None or age_s > input_timeout_s:
        level = WARN
        message = 'no landmarks yet' if age_s is None else 'no landmarks for %.1f s' % age_s
    elif last is not None and last.name:
        level, message = OK, 'recognising %s (%.2f)' % (last.name, last.probability)
    else:
        level = OK
        message = 'nothing recognised (%s)' % last.reason if last is not None and last.reason else 'nothing recognised'
    values = [('input_rate_hz', '%.1f' % inputs.rate_hz()), ('last_input_age_s', format_age(age_s)),
              ('gesture_rate_hz', '%.1f' % gestures.rate_hz()), ('dropped_messages', str(dropped)),
              ('gesture', last.name if last else ''),
              ('probability', '%.3f' % last.probability if last else ''),
              ('top_class', last.top_name if last else ''),
              ('top_probability', '%.3f' % last.top_probability if last else ''),
              ('reason', last.reason if last else ''),
              ('threshold', '%g' % detector.default_threshold),
              ('smoothing_frames', str(detector.smoother.frames))]
    return Status(level, message, values)


def overlay_anchor(landmarks, width, height):
    """Where the report drew its box: beside the left ear, in pixels; top-left without a pose.

    Args:
        landmarks: dict part -> array or None.
        width, height: image size in pixels.
    """
    from sk_tracking.perception.landmarks import Pose
    pose = landmarks.get('pose')
    if pose is None:
        return 10, 10
    return int(pose[Pose.LEFT_EAR, 0] * width), int(pose[Pose.LEFT_EAR, 1] * height)


def overlay_lines(result):
    """The report's two lines: CLASS and PROB of the model's answer for the frame."""
    name = result.name or result.top_name or '-'
    return ['CLASS %s' % name, 'PROB %.2f' % (result.probability if result.name else result.top_probability)]


def draw_overlay(image, result, landmarks):
    """Draws the CLASS/PROB box beside the person's left ear onto ``image`` (in place)."""
    from sk_tracking.perception.drawing import draw_text_box
    height, width = image.shape[:2]
    x, y = overlay_anchor(landmarks, width, height)
    colour = (16, 117, 245) if result.name else (90, 90, 90)  # the report's orange when recognised
    return draw_text_box(image, overlay_lines(result), origin=(x + 10, y - 30), bg=colour)


DetectorConfig = collections.namedtuple('DetectorConfig', [
    'model', 'data_dir', 'allow_outside_data_dir', 'model_sha256', 'threshold', 'thresholds',
    'smoothing_frames', 'actions', 'required_parts', 'image_topic', 'source', 'input_timeout_s',
    'queue_size'])

#: The H_Topic queue in wall-clock time: a camera's newest frame wins (DESIGN.md, Time).
LIVE_QUEUE_SIZE = 1


def detector_config(lookup, sim_time=False):
    """The detector node's parameters, validated (those that need the model come raw).

    Parameters: ``model`` (bundle name or path, required), ``data_dir`` (default
    ``~/.ros/sk_tracking``, expanded here), ``allow_outside_data_dir`` (false),
    ``model_sha256`` ('' for no extra check), ``threshold`` (0.7), ``thresholds`` (dict
    class -> probability; checked against the model by :func:`parse_thresholds`),
    ``smoothing_frames`` (1), ``actions`` (YAML path, '' for none), ``required_parts``
    ('' for the model's own), ``image_topic`` ('' for no overlay), ``source`` (the
    Gesture ``source`` field; '' for the model's name), ``input_timeout_s`` (2.0: no
    landmarks for this long is a WARN on /diagnostics; at most 600), ``queue_size`` (the
    H_Topic subscriber's queue: 1 live, 100 with ``sim_time``, at most 1000; see
    :func:`sk_tracking.core.params.input_queue_size`).

    Args:
        lookup: callable name -> value or ``params.MISSING``.
        sim_time: the node runs with ``/use_sim_time`` (a replay: every frame counts).

    Raises:
        ParameterError: naming the first bad parameter.
    """
    from sk_tracking.data.project import DEFAULT_DATA_DIR, expand_data_dir
    from sk_tracking.perception.layout import LayoutError, parse_parts
    from sk_tracking.core.params import Params, input_queue_size, parse_enable

    params = Params(lookup)
    get, text = params.raw, params.text

    model = text('model')
    if not model:
        raise ParameterError('parameter model is required: a bundle name in <data_dir>/models or a path')
    data_dir = text('data_dir', DEFAULT_DATA_DIR)
    if not data_dir:
        raise ParameterError('parameter data_dir must be a folder path')
    frames = get('smoothing_frames', 1)
    if isinstance(frames, bool) or not isinstance(frames, int) or frames < 1:
        raise ParameterError('parameter smoothing_frames must be a whole number >= 1, got %r' % (frames,))
    parts = get('required_parts', '')
    try:
        required = parse_parts(parts) if parts not in ('', None, []) else None
    except LayoutError as exc:
        raise ParameterError('parameter required_parts: %s' % exc) from None
    thresholds = get('thresholds', {})
    if not isinstance(thresholds, (dict, str)):
        raise ParameterError('parameter thresholds must be a dict class -> probability, got %r' % (thresholds,))
    return DetectorConfig(
        model=model, data_dir=expand_data_dir(data_dir),
        allow_outside_data_dir=parse_enable(get('allow_outside_data_dir', False), 'allow_outside_data_dir'),
        model_sha256=text('model_sha256') or None,
        threshold=parse_float(get('threshold', DEFAULT_THRESHOLD), 'threshold', 0.0, 1.0),
        thresholds=thresholds, smoothing_frames=frames, actions=text('actions'),
        required_parts=required, image_topic=params.topic('image_topic', '', optional=True), source=text('source'),
        input_timeout_s=params.positive('input_timeout_s', 2.0, maximum=600.0),
        queue_size=input_queue_size(params, sim_time, LIVE_QUEUE_SIZE))


def build_detector(config):
    """Loads the bundle and the action map of a :class:`DetectorConfig` into a :class:`Detector`.

    Raises:
        ParameterError: naming ``model``, ``thresholds``, ``required_parts`` or ``actions``.
    """
    from sk_tracking.core.actions import action_map_parameter
    from sk_tracking.learning.bundle import BundleError, load
    try:
        bundle = load(config.model, config.data_dir, config.allow_outside_data_dir, config.model_sha256)
    except BundleError as exc:
        raise ParameterError('parameter model: %s' % exc) from None
    thresholds = parse_thresholds(config.thresholds, bundle.classes)
    action_map = action_map_parameter(config.actions)
    try:
        return Detector(bundle, thresholds, config.threshold, config.smoothing_frames, action_map,
                        config.required_parts)
    except ValueError as exc:
        raise ParameterError('parameter required_parts: %s' % exc) from None
