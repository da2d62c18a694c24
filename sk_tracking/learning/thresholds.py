"""The per-class probability a class must reach before the detector accepts it."""

import dataclasses
from typing import Any, Callable, Dict, Sequence

from sk_tracking.core.params import ParameterError
from sk_tracking.learning.detector_parameters import DETECTOR_PARAMETERS


def parse_thresholds(value: Any, classes: Sequence[str], name: str = 'thresholds') -> Dict[str, float]:
    """Per-class thresholds from a parameter value.

    The form is checked with the node's other parameters; the keys only once the model is
    loaded. Each probability has the bounds of the declared ``threshold``.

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
        entry = dataclasses.replace(DETECTOR_PARAMETERS['threshold'], name='%s/%s' % (name, key), tunable=False)
        out[key] = entry.read(_constant(number))
    return out


def _constant(value: Any) -> Callable[[str], Any]:
    return lambda _name: value
