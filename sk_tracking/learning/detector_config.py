"""The detector node's configuration: its declared parameters read, then the bundle loaded."""

import collections
from typing import Callable

from sk_tracking.core.actions import action_map_parameter
from sk_tracking.core.params import MISSING, REPLAY_QUEUE_SIZE, ParameterError
from sk_tracking.data.parameters import optional_parts
from sk_tracking.data.project import expand_data_dir
from sk_tracking.learning.bundle import BundleError, load
from sk_tracking.learning.detector import Detector
from sk_tracking.learning.detector_parameters import DETECTOR_PARAMETERS
from sk_tracking.learning.thresholds import parse_thresholds

DetectorConfig = collections.namedtuple('DetectorConfig', [
    'model', 'data_dir', 'allow_outside_data_dir', 'model_sha256', 'threshold', 'thresholds',
    'smoothing_frames', 'actions', 'required_parts', 'image_topic', 'source', 'input_timeout_s',
    'queue_size'])


def detector_config(lookup: Callable, sim_time: bool = False) -> DetectorConfig:
    """The detector node's parameters (:data:`DETECTOR_PARAMETERS`), validated; those that
    need the model (``thresholds``' classes) are checked by :func:`build_detector`.

    ``data_dir`` is expanded here, at run time. ``required_parts`` '' is None (the
    model's own). ``queue_size`` defaults to ``REPLAY_QUEUE_SIZE`` under ``sim_time``
    (see :func:`sk_tracking.core.params.input_queue_size`).

    Args:
        lookup: callable name -> value or ``params.MISSING``.
        sim_time: the node runs with ``/use_sim_time`` (a replay: every frame counts).

    Raises:
        ParameterError: naming the first bad parameter.
    """
    def with_replay_queue(name):
        value = lookup(name)
        return REPLAY_QUEUE_SIZE if value is MISSING and name == 'queue_size' and sim_time else value

    v = DETECTOR_PARAMETERS.read(with_replay_queue)
    return DetectorConfig(
        model=v.model, data_dir=expand_data_dir(v.data_dir), allow_outside_data_dir=v.allow_outside_data_dir,
        model_sha256=v.model_sha256 or None, threshold=v.threshold, thresholds=v.thresholds,
        smoothing_frames=v.smoothing_frames, actions=v.actions, required_parts=optional_parts(v.required_parts),
        image_topic=v.image_topic, source=v.source, input_timeout_s=v.input_timeout_s, queue_size=v.queue_size)


def build_detector(config: DetectorConfig) -> Detector:
    """Loads the bundle and the action map of a :class:`DetectorConfig` into a :class:`Detector`.

    Raises:
        ParameterError: naming ``model``, ``thresholds``, ``required_parts`` or ``actions``.
    """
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
