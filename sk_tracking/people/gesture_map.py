"""The claim and release gestures an action map names, in its ``operator:`` block.

The block sits beside the detector's ``mapping:`` (which ignores it), so one file says
both what each gesture class does and how a person takes control::

    mapping:
      GO: {action: GO, min_probability: 0.7}
    operator:
      claim: both_hands_up
      release: one_hand_up
"""

from typing import Dict

from sk_tracking.core.config_files import load_yaml
from sk_tracking.people.gestures import GESTURES, OperatorError, known_gestures

#: The block's keys -> the operator parameters they stand for.
MAP_KEYS = {'claim': 'claim_gesture', 'release': 'release_gesture'}


def gestures_from_action_map(path: str) -> Dict[str, str]:
    """The claim and release gestures an action map names in its ``operator:`` block.

    Args:
        path: the action map YAML file.

    Returns:
        dict with 'claim_gesture' and/or 'release_gesture' (empty without a block).

    Raises:
        OperatorError: the file cannot be read, or the block is not a dict of known keys
            naming known gestures; the message names the file and the key.
    """
    data = load_yaml(path, OperatorError, 'the action mapping')
    block = data.get('operator') if isinstance(data, dict) else None
    if block is None:
        return {}
    if not isinstance(block, dict):
        raise OperatorError('%s: "operator" must be a dict with claim and release gestures, got %r' % (path, block))
    unknown = sorted(str(k) for k in block if k not in MAP_KEYS)
    if unknown:
        raise OperatorError('%s: operator: unknown key %s (use claim, release)' % (path, ', '.join(unknown)))
    found = {}
    for key, value in block.items():
        if not isinstance(value, str) or value not in GESTURES:  # a list is no name (and unhashable)
            raise OperatorError('%s: operator.%s must be one of %s, got %r' % (path, key, known_gestures(), value))
        found[MAP_KEYS[key]] = value
    return found
