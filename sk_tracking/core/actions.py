"""Gesture class -> robot action mapping, loaded from YAML and validated at start-up.

Replaces the original project's interactive set-up (a keyboard prompt per class) with a
file, in the shape joy_teleop uses for its commands: one entry per class, each naming
the action and the lowest probability at which it fires::

    mapping:
      GO:    {action: GO,    min_probability: 0.7}
      RIGHT: {action: RIGHT, min_probability: 0.6}

Every action any node understands is listed once, in :data:`KNOWN_ACTIONS`.
"""

import math
from typing import Any, Dict, Iterable, Mapping, Optional, Tuple

from sk_tracking.core.config_files import brief, cut, load_yaml
from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.params import ParameterError
#: Every action a gesture can map to. Mobile base: GO, BACK, LEFT, RIGHT, STOP. Drone:
#: TAKEOFF, LAND, EMERGENCY, FLIP_L/R/F/B, UP, DOWN, FORWARD, BACKWARD. Body demos: SWAY.
#: NONE maps a class on purpose to nothing (a "rest" pose), so it is not an error.
KNOWN_ACTIONS = (
    'GO', 'BACK', 'LEFT', 'RIGHT', 'STOP',
    'TAKEOFF', 'LAND', 'EMERGENCY', 'FLIP_L', 'FLIP_R', 'FLIP_F', 'FLIP_B',
    'UP', 'DOWN', 'FORWARD', 'BACKWARD', 'SWAY', 'NONE',
)

#: Default ``min_probability`` of an entry that does not give one.
DEFAULT_MIN_PROBABILITY = 0.7

_ENTRY_KEYS = ('action', 'min_probability')


class ActionMapError(ConfigurationError):
    """The mapping cannot be used. The message names the file and entry at fault."""


class ActionMap:
    """Looks up the action of a recognised class, honouring the class's threshold.

    Args:
        entries: dict class name -> (action, min_probability), already validated; use
            :meth:`from_dict` or :meth:`from_yaml` to build one from user data.
    """

    def __init__(self, entries: Mapping[str, Tuple[str, float]]) -> None:
        self._entries = dict(entries)

    @classmethod
    def from_dict(cls, data: Any, origin: str = 'mapping') -> 'ActionMap':
        """Builds a map from ``{'mapping': {class: {action, min_probability}}}``.

        Args:
            data: the parsed YAML document.
            origin: how error messages name the source (a file path, "mapping").

        Raises:
            ActionMapError: the document has no ``mapping`` dict, or an entry is not a
                dict, has unknown keys, an action not in KNOWN_ACTIONS, or a
                min_probability that is not a number in [0, 1]. The message names the entry.
        """
        if not isinstance(data, dict) or 'mapping' not in data:
            raise ActionMapError('%s: expected a top-level "mapping:" dict of class -> '
                                 '{action, min_probability}' % origin)
        mapping = data['mapping']
        if not isinstance(mapping, dict) or not mapping:
            raise ActionMapError('%s: "mapping" must be a non-empty dict of class -> '
                                 '{action, min_probability}, got %s' % (origin, brief(mapping)))
        entries: Dict[str, Tuple[str, float]] = {}
        for name, entry in mapping.items():
            entries[str(name)] = _parse_entry(origin, str(name), entry)
        return cls(entries)

    @classmethod
    def from_yaml(cls, path: str) -> 'ActionMap':
        """Reads and validates a mapping file.

        Raises:
            ActionMapError: the file cannot be read or parsed, or an entry is bad (see
                :meth:`from_dict`).
        """
        return cls.from_dict(load_yaml(path, ActionMapError, 'the action mapping'), origin=str(path))

    @property
    def classes(self) -> Tuple[str, ...]:
        """The mapped class names, in file order."""
        return tuple(self._entries)

    def entry(self, class_name: str) -> Tuple[str, float]:
        """(action, min_probability) of ``class_name``; raises KeyError when unmapped."""
        return self._entries[class_name]

    def lookup(self, class_name: str, probability: Any) -> str:
        """The action of ``class_name`` at ``probability``.

        Args:
            class_name: recognised class ("" for nobody).
            probability: classifier confidence in [0, 1].

        Returns:
            The action (a member of KNOWN_ACTIONS), or "" when the class is unmapped,
            the probability is below the class's min_probability, or not a number.
        """
        entry = self._entries.get(class_name)
        if entry is None:
            return ''
        action, min_probability = entry
        try:
            probability = float(probability)
        except (TypeError, ValueError):
            return ''
        if math.isnan(probability) or probability < min_probability:
            return ''
        return action

    def unknown_classes(self, classes: Iterable[str]) -> Tuple[str, ...]:
        """The mapped class names that are not in ``classes`` (a model's), in file order."""
        known = set(classes)
        return tuple(name for name in self._entries if name not in known)

    def __repr__(self) -> str:
        return 'ActionMap(%s)' % brief(self._entries)


def _parse_entry(origin: str, name: str, entry: Any) -> Tuple[str, float]:
    where = '%s: entry %s' % (origin, cut(name, 60))
    if not isinstance(entry, dict):
        raise ActionMapError('%s must be a dict {action: ..., min_probability: ...}, got %s'
                             % (where, brief(entry)))
    unknown = sorted(str(k) for k in entry if k not in _ENTRY_KEYS)
    if unknown:
        raise ActionMapError('%s has unknown key(s) %s; allowed: %s'
                             % (where, cut(', '.join(unknown)), ', '.join(_ENTRY_KEYS)))
    if 'action' not in entry:
        raise ActionMapError('%s has no "action"' % where)
    action = entry['action']
    if not isinstance(action, str) or action not in KNOWN_ACTIONS:
        raise ActionMapError('%s: unknown action %s; known actions: %s'
                             % (where, brief(action), ', '.join(KNOWN_ACTIONS)))
    min_probability = entry.get('min_probability', DEFAULT_MIN_PROBABILITY)
    if isinstance(min_probability, bool) or not isinstance(min_probability, (int, float)):
        raise ActionMapError('%s: min_probability must be a number in [0, 1], got %s'
                             % (where, brief(min_probability)))
    if not 0.0 <= min_probability <= 1.0:  # also refuses NaN
        raise ActionMapError('%s: min_probability must be in [0, 1], got %g' % (where, min_probability))
    return action, float(min_probability)


def action_map_parameter(path: Optional[str], name: str = 'actions') -> Optional[ActionMap]:
    """The ActionMap a node's YAML-path parameter names; None for "" (no mapping).

    Raises:
        sk_tracking.core.params.ParameterError: naming the parameter, with the map's own error.
    """
    if not path:
        return None
    try:
        return ActionMap.from_yaml(path)
    except ActionMapError as exc:
        raise ParameterError('parameter %s: %s' % (name, exc)) from None


def check_mapped_classes(action_map: Optional[ActionMap], classes: Iterable[str], name: str = 'actions') -> None:
    """Refuses an action map with keys the model cannot output (a typo maps nothing).

    Classes the model has but the map lacks are fine: they map to no action.

    Args:
        action_map: an :class:`ActionMap`, or None (no map: nothing to check).
        classes: the model's class names.
        name: the parameter that named the map file, for the message.

    Raises:
        sk_tracking.core.params.ParameterError: naming the parameter, the unknown keys and the
            model's classes.
    """
    if action_map is None:
        return
    unknown = action_map.unknown_classes(classes)
    if unknown:
        raise ParameterError('parameter %s: the map has class(es) %s that the model does not have; '
                             'the model\'s classes: %s'
                             % (name, cut(', '.join(unknown), 200), cut(', '.join(map(str, classes)), 200)))
