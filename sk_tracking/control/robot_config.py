"""Robot config files (``config/robots/*.yaml``), read strictly for robot control.

roslaunch's ``<rosparam command="load" file=...>`` reads these files with PyYAML's own
rules: a key given twice keeps the *last* value, silently. A second ``timeout_s: 1.5``
further down a file would then replace the ``timeout_s: 0.5`` its author reads at the
top; the hard bounds of :data:`sk_tracking.control.limits.LIMITS` catch only values past
them. The launch files therefore pass the file's path (``~robot_config``) and robot
control reads it here, with :func:`sk_tracking.core.config_files.load_yaml` (duplicate keys,
anchors and boolean keys refused, naming the line), refusing any key robot control does
not know as well: a misspelt ``timout_s`` would otherwise leave the default in force.

Precedence: a parameter set explicitly on the node (``_timeout_s:=1.0``, a ``<param>``
inside its ``<node>``) wins over the file's value, which wins over the built-in default,
as it did when the file was loaded into the node's namespace and a ``<param>`` after it
replaced one of its values.
"""

from typing import Any, Callable, Dict, Mapping

import yaml

from sk_tracking.control.robot_control_config import NODE_ONLY, RobotControlConfig
from sk_tracking.core import files
from sk_tracking.core.config_files import StrictLoader, brief, load_yaml
from sk_tracking.core.params import MISSING, ParameterError

__all__ = ['ROBOT_CONFIG_KEYS', 'RobotConfigError', 'load_robot_config', 'layered_lookup', 'robot_config_lookup']

#: Every key a robot config may set: robot control's parameters, but for the node's own
#: (its input queue is not the robot's).
ROBOT_CONFIG_KEYS = frozenset(RobotControlConfig._fields) - NODE_ONLY
#: Values of ``robot_config`` that mean "no file" (the launch files' sentinel, and unset).
NO_FILE = ('', 'none')


class RobotConfigError(ParameterError):
    """A robot config file that cannot be used; the message names the parameter, file and line."""


def _key_lines(path: str) -> Dict[Any, int]:
    """Line (1-based) of each top-level key, for messages about a file that has loaded."""
    # Read as load_yaml read it (a regular file within its bound), not opened a second way.
    node = yaml.compose(files.read_text(path, files.MAX_CONFIG_BYTES), Loader=StrictLoader)  # noqa: S506
    return {key.value: key.start_mark.line + 1 for key, _ in getattr(node, 'value', ())
            if isinstance(key, yaml.ScalarNode)}


def load_robot_config(path: str) -> Dict[str, Any]:
    """The settings of one robot config file, as a dict of robot control parameters.

    Args:
        path: the YAML file (a mapping of robot control parameters, see
            ``config/robots/summit_xl.yaml``).

    Returns:
        dict: parameter name -> value, exactly as written (the bounds are checked by
        :func:`sk_tracking.control.robot_control_config.robot_control_config`).

    Raises:
        RobotConfigError: the file cannot be read, is not strict YAML (a duplicate key, an
            anchor, a boolean key: with its line), is not a non-empty mapping, or sets a
            key robot control does not have (with its line). The message starts
            ``parameter robot_config: PATH:``.
    """
    prefix = 'parameter robot_config: '
    try:
        content = load_yaml(path, RobotConfigError, 'the robot config')
    except RobotConfigError as exc:
        raise RobotConfigError(prefix + str(exc)) from None
    if not isinstance(content, dict) or not content:
        raise RobotConfigError('%s%s: must be a mapping of robot control parameters (%s), got %s'
                               % (prefix, path, ', '.join(sorted(ROBOT_CONFIG_KEYS)), brief(content)))
    unknown = sorted((str(k) for k in content if k not in ROBOT_CONFIG_KEYS))
    if unknown:
        line = _key_lines(path).get(unknown[0])
        raise RobotConfigError('%s%s: %sunknown key %s (robot control has %s)'
                               % (prefix, path, 'line %d: ' % line if line else '', brief(unknown[0]),
                                  ', '.join(sorted(ROBOT_CONFIG_KEYS))))
    return dict(content)


def layered_lookup(explicit: Callable[[str], Any], file_values: Mapping[str, Any]) -> Callable[[str], Any]:
    """A lookup that answers from ``explicit`` first, then from ``file_values``.

    Args:
        explicit: callable name -> value or MISSING (the node's own parameters).
        file_values: dict of a robot config file's settings.
    """
    def lookup(name: str) -> Any:
        value = explicit(name)
        return file_values.get(name, MISSING) if value is MISSING else value
    return lookup


def robot_config_lookup(explicit: Callable[[str], Any]) -> Callable[[str], Any]:
    """Robot control's parameter lookup: explicit parameters over the ``robot_config`` file.

    Args:
        explicit: callable name -> value or MISSING (``private_lookup`` in the node); its
            ``robot_config`` names the file, absent or ``none`` for no file.

    Raises:
        RobotConfigError: see :func:`load_robot_config`.
    """
    path = explicit('robot_config')
    if path is MISSING or str(path).strip() in NO_FILE:
        return explicit
    return layered_lookup(explicit, load_robot_config(str(path)))
