"""The velocity multiplexer's configuration: its YAML file and its node parameters, without rospy.

The file (``config/cmd_vel_mux.yaml``) declares the inputs and the locks as data, the
way twist_mux does::

    inputs:
      - {name: gestures, topic: gestures/cmd_vel, priority: 100, timeout_s: 0.5}
      - {name: fall_sway, topic: fall/cmd_vel, priority: 200, timeout_s: 0.5}
    locks:
      - {name: fall_alarm, topic: alarm, kind: alarm, priority: 150}

It is read with :func:`sk_tracking.core.config_files.load_yaml` (duplicate keys, anchors
and boolean keys refused) and every entry is checked here: an unknown key, a missing
one, a name or topic given twice, a priority outside 0-255 or a timeout that is not a
finite number within its bound ends the node, the message naming the file, the line and
the key (``inputs[1].timeout_s``).
"""

import collections
import math
import re
from typing import Any, Callable, Dict, NoReturn, Optional, Tuple

import yaml

from sk_tracking.control.limits import LIMITS
from sk_tracking.control.robot_control_config import check_topic_name
from sk_tracking.core import files
from sk_tracking.core.config_files import StrictLoader, brief, load_yaml
from sk_tracking.core.declarations import REQUIRED, Declaration, Lookup, Parameter
from sk_tracking.core.params import MISSING, ParameterError

MuxInput = collections.namedtuple('MuxInput', ['name', 'topic', 'priority', 'timeout_s'])
MuxInput.__doc__ = """One velocity source: geometry_msgs/Twist on ``topic``.

Attributes:
    name: a short name (letters, digits, "_"), for ``~selected`` and /diagnostics.
    topic: the Twist topic (relative names resolve in the mux's namespace).
    priority: 0-255; the highest fresh input wins.
    timeout_s: silence after which the input is stale and ignored, seconds in
        (0, ``LIMITS['timeout_s']`` upper bound].
"""

MuxLock = collections.namedtuple('MuxLock', ['name', 'topic', 'priority', 'timeout_s', 'kind'])
MuxLock.__doc__ = """One lock: while held it forces zero for every input at or below ``priority``.

Attributes:
    name: a short name (letters, digits, "_").
    topic: a std_msgs/Bool (``kind`` "bool": ``data`` true = locked) or an
        sk_tracking/Alarm topic (``kind`` "alarm": ``active`` true = locked).
    priority: 0-255.
    timeout_s: None (no timeout: the last state holds, for latched topics such as the
        fall alarm; unlocked until the first message), or seconds in (0,
        :data:`LOCK_TIMEOUT_MAX_S`]: a lock whose publisher is silent that long is held
        (a heartbeat: a dead e-stop node stops the base), and so is one never heard.
    kind: ``"bool"`` or ``"alarm"``.
"""

MuxConfig = collections.namedtuple('MuxConfig', ['config', 'inputs', 'locks', 'output_topic', 'stop_repeats',
                                                 'rate_hz'])

#: Lock kinds and the message field that says "locked".
LOCK_KINDS = {'bool': 'data', 'alarm': 'active'}
INPUT_KEYS = ('name', 'topic', 'priority', 'timeout_s')
LOCK_KEYS = ('name', 'topic', 'priority', 'timeout_s', 'kind')
LOCK_REQUIRED = ('name', 'topic', 'priority', 'kind')
TOP_KEYS = ('inputs', 'locks')
PRIORITY_RANGE = (0, 255)
#: An input goes stale after at most as long as robot control's watchdog may wait.
INPUT_TIMEOUT_MAX_S = LIMITS['timeout_s'][1]
#: A heartbeat lock: a minute of silence at the most before it holds the base.
LOCK_TIMEOUT_MAX_S = 60.0
DEFAULT_OUTPUT_TOPIC = 'cmd_vel'
DEFAULT_STOP_REPEATS = 3
DEFAULT_RATE_HZ = 50.0
_NAME = re.compile(r'^[A-Za-z][A-Za-z0-9_]*$')


class MuxConfigError(ParameterError):
    """A mux config file or parameter that cannot be used; the message names it (file, line, key)."""


def _lines(path: str) -> Optional[yaml.Node]:
    """The composed YAML tree of ``path`` (for line numbers), or None."""
    try:
        # Read as load_yaml read it (a regular file within its bound), not opened a second way.
        return yaml.compose(files.read_text(path, files.MAX_CONFIG_BYTES), Loader=StrictLoader)  # noqa: S506
    except (OSError, yaml.YAMLError, UnicodeDecodeError):
        return None


def _line_of(tree: Optional[yaml.Node], section: str, index: Optional[int] = None,
             key: Optional[str] = None) -> Optional[int]:
    """1-based line of ``section[index].key`` (as far down as it exists) in the composed tree."""
    node, line = tree, None
    for step in (section, index, key):
        if step is None or node is None:
            break
        if isinstance(node, yaml.MappingNode):
            pair = next(((k, v) for k, v in node.value if isinstance(k, yaml.ScalarNode) and k.value == step), None)
            node = pair[1] if pair else None
            if pair:
                line = pair[0].start_mark.line + 1
        elif isinstance(node, yaml.SequenceNode) and isinstance(step, int) and step < len(node.value):
            node = node.value[step]
            line = node.start_mark.line + 1
        else:
            node = None
    return line


def load_mux_config(path: str, resolve_name: Optional[Callable[[str], str]] = None
                    ) -> Tuple[Tuple[MuxInput, ...], Tuple[MuxLock, ...]]:
    """Reads and checks the mux's YAML file.

    Args:
        path: the file.
        resolve_name: optional callable topic -> resolved name (the node passes
            rospy.resolve_name), so two spellings of one topic count as one.

    Returns:
        (inputs, locks): tuples of :class:`MuxInput` and :class:`MuxLock`.

    Raises:
        MuxConfigError: starting ``parameter config: PATH:``, naming the line and key.
    """
    prefix = 'parameter config: '
    try:
        content = load_yaml(path, MuxConfigError, 'the mux config')
    except MuxConfigError as exc:
        raise MuxConfigError(prefix + str(exc)) from None
    tree = _lines(path)

    def fail(message: str, section: Optional[str] = None, index: Optional[int] = None,
             key: Optional[str] = None) -> NoReturn:
        line = _line_of(tree, section, index, key) if section else None
        raise MuxConfigError('%s%s: %s%s' % (prefix, path, 'line %d: ' % line if line else '', message))

    if not isinstance(content, dict):
        fail('must be a mapping with inputs (and locks), got %s' % brief(content))
    for key in content:
        if key not in TOP_KEYS:
            fail('unknown key %s (the mux config has %s)' % (brief(key), ', '.join(TOP_KEYS)), key)
    if not isinstance(content.get('inputs'), list) or not content['inputs']:
        fail('inputs must be a non-empty list of {name, topic, priority, timeout_s}, got %s'
             % brief(content.get('inputs')), 'inputs' if 'inputs' in content else None)
    locks = content.get('locks') or []
    if not isinstance(locks, list):
        fail('locks must be a list of {name, topic, priority, kind, timeout_s}, got %s' % brief(locks), 'locks')

    names: Dict[str, str] = {}
    topics: Dict[str, str] = {}
    entries = []
    for section, items, keys, required in (('inputs', content['inputs'], INPUT_KEYS, INPUT_KEYS),
                                           ('locks', locks, LOCK_KEYS, LOCK_REQUIRED)):
        for i, item in enumerate(items):
            where = '%s[%d]' % (section, i)
            if not isinstance(item, dict):
                fail('%s must be a mapping of %s, got %s' % (where, ', '.join(keys), brief(item)), section, i)
            for key in item:
                if key not in keys:
                    fail('%s: unknown key %s (%s have %s)' % (where, brief(key), section, ', '.join(keys)),
                         section, i, key)
            for key in required:
                if key not in item:
                    fail('%s: %s is missing' % (where, key), section, i)
            values = {}
            for key in keys:
                problem, value = _check(section, key, item.get(key))
                if problem:
                    fail('%s.%s %s' % (where, key, problem), section, i, key)
                values[key] = value
            if values['name'] in names:
                fail('%s.name %s is given twice (first at %s)' % (where, values['name'], names[values['name']]),
                     section, i, 'name')
            names[values['name']] = where
            resolved = resolve_name(values['topic']) if resolve_name else values['topic']
            if resolved in topics:
                fail('%s.topic %s is given twice (first at %s)' % (where, resolved, topics[resolved]),
                     section, i, 'topic')
            topics[resolved] = where
            entries.append((section, values))
    inputs = tuple(MuxInput(**v) for s, v in entries if s == 'inputs')
    return inputs, tuple(MuxLock(**v) for s, v in entries if s == 'locks')


def _check(section: str, key: str, value: Any) -> Tuple[Optional[str], Any]:
    """(problem or None, the value to keep) for one entry's ``key``."""
    if key == 'name':
        if not isinstance(value, str) or not _NAME.match(value):
            return 'must be a name (a letter, then letters, digits and "_"), got %s' % brief(value), None
        return None, value
    if key == 'topic':
        return check_topic_name(value), value
    if key == 'priority':
        low, high = PRIORITY_RANGE
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            return 'must be a whole number in [%d, %d], got %s' % (low, high, brief(value)), None
        return None, value
    if key == 'kind':
        if value not in LOCK_KINDS:
            return 'must be one of %s, got %s' % (', '.join(LOCK_KINDS), brief(value)), None
        return None, value
    # timeout_s: required for inputs, optional (None: no timeout) for locks.
    if value is None and section == 'locks':
        return None, None
    longest = INPUT_TIMEOUT_MAX_S if section == 'inputs' else LOCK_TIMEOUT_MAX_S
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or not 0 < value <= longest:
        return 'must be a finite number of seconds in (0, %g], got %s' % (longest, brief(value)), None
    return None, float(value)


#: The mux node's parameters; ``config`` is set to the package's file when the node is not
#: given one (the node knows where the package is, the library does not).
MUX_PARAMETERS = Declaration('cmd_vel_mux', [
    Parameter('config', 'text', REQUIRED,
              "the YAML of inputs and locks (unset: the package's config/cmd_vel_mux.yaml)"),
    Parameter('output_topic', 'topic', DEFAULT_OUTPUT_TOPIC, "the base's Twist topic"),
    Parameter('stop_repeats', 'integer', DEFAULT_STOP_REPEATS, 'zero Twists sent when every input went silent',
              minimum=LIMITS['stop_repeats'][0], maximum=LIMITS['stop_repeats'][1]),
    Parameter('rate_hz', 'number', DEFAULT_RATE_HZ, 'the highest Twist rate, and the rate of the repeats',
              minimum=LIMITS['rate_hz'][0], maximum=LIMITS['rate_hz'][1], unit='Hz'),
], 'several Twist inputs into one base: priorities, per-input timeouts, locks')


def mux_config(lookup: Lookup, default_config: str,
               resolve_name: Optional[Callable[[str], str]] = None) -> MuxConfig:
    """Reads and checks the mux node's parameters (:data:`MUX_PARAMETERS`) and its config file.

    Args:
        lookup: callable name -> value or MISSING (the node's private parameters).
        default_config: the config file used when ``config`` is not set.
        resolve_name: optional callable topic -> resolved name.

    Returns:
        MuxConfig.

    Raises:
        ParameterError: naming the parameter (MuxConfigError for the file, naming
            ``config``, the file, the line and the key).
    """
    def with_default(name: str) -> Any:
        value = lookup(name)
        return default_config if name == 'config' and value is MISSING else value
    v = MUX_PARAMETERS.read(with_default)
    inputs, locks = load_mux_config(v.config, resolve_name)
    resolve = resolve_name or (lambda name: name)
    for entry in inputs + locks:
        if resolve(entry.topic) == resolve(v.output_topic):
            # The mux would feed its own output back in.
            raise ParameterError('parameter output_topic: %s is also the topic of %s in %s'
                                 % (resolve(v.output_topic), entry.name, v.config))
    return MuxConfig(v.config, inputs, locks, v.output_topic, v.stop_repeats, v.rate_hz)
