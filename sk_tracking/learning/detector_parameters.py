"""The detector node's parameters, declared once (:data:`DETECTOR_PARAMETERS`).

Its config builder (:mod:`sk_tracking.learning.detector_config`) reads them, the
:class:`sk_tracking.learning.detector.Detector` takes its live tunables' bounds from them,
and ``docs/parameters.md`` shows them.
"""

from typing import Any

from sk_tracking.core.config_files import brief
from sk_tracking.core.declarations import REQUIRED, Declaration, Parameter
from sk_tracking.core.params import MAX_QUEUE_SIZE, REPLAY_QUEUE_SIZE
from sk_tracking.data.parameters import DATA_DIR_PARAMETER, parts_problem

#: The original project's probability threshold for every class but one.
DEFAULT_THRESHOLD = 0.7
#: The H_Topic queue in wall-clock time: a camera's newest frame wins (DESIGN.md, Time).
LIVE_QUEUE_SIZE = 1


def _thresholds_problem(value: Any) -> str:
    return '' if isinstance(value, (dict, str)) else 'must be a dict class -> probability, got %s' % brief(value)


DETECTOR_PARAMETERS = Declaration('detector.py', [
    Parameter('model', 'text', REQUIRED, 'a bundle name in <data_dir>/models or a path'),
    DATA_DIR_PARAMETER,
    Parameter('allow_outside_data_dir', 'flag', False, 'a model path may resolve outside data_dir'),
    Parameter('model_sha256', 'text', '', 'the SHA-256 the bundle must have ("": no extra check)'),
    Parameter('threshold', 'number', DEFAULT_THRESHOLD, 'minimum probability of classes without their own threshold',
              minimum=0.0, maximum=1.0, tunable=True),
    Parameter('thresholds', 'value', {}, 'class -> minimum probability, a dict or "CLASS:P,CLASS:P"',
              check=_thresholds_problem),
    # No upper bound at start-up; live tuning offers at least detector.MAX_TUNED_SMOOTHING_FRAMES.
    Parameter('smoothing_frames', 'integer', 1, 'consecutive frames a class must hold before it is published',
              minimum=1, tunable=True),
    Parameter('actions', 'text', '', 'the action-map YAML ("": no actions)'),
    Parameter('required_parts', 'value', '', 'comma list of parts a frame must hold ("": the model\'s own)',
              check=parts_problem),
    Parameter('image_topic', 'topic', '', 'images the CLASS/PROB box is drawn on, to gesture_image ("": none)',
              optional=True),
    Parameter('source', 'text', '', 'the Gesture source field ("": the model\'s name)'),
    Parameter('input_timeout_s', 'number', 2.0, 'no landmarks for this long is a WARN on /diagnostics',
              minimum=0.0, maximum=600.0, above=True, unit='s'),
    Parameter('queue_size', 'integer', LIVE_QUEUE_SIZE,
              'H_Topic subscriber queue (default %d under /use_sim_time: every frame of a replay)'
              % REPLAY_QUEUE_SIZE, minimum=1, maximum=MAX_QUEUE_SIZE),
], 'classifies every H_Topic frame with a trained bundle and publishes a Gesture')
