"""dynamic_reconfigure servers built at run time from a node's :class:`Tunable` list.

dynamic_reconfigure normally generates a Python config module from a ``.cfg`` file at
build time (``generate_dynamic_reconfigure_options`` in CMake). Here the description is
built when the node starts, from the library's own list of what may change
(``tunables()``: name, kind, value in force, bounds, description), because the bounds are
not known at build time: robot control's speed maxima are the configured ones from its
robot YAML or parameters. So ``dynparam`` and rqt_reconfigure show the bounds the library
enforces, and the library checks every change again (it raises a ValueError subclass on
NaN, infinity or an unknown name; the server's own clamp lets NaN through).

The server lives in the node's private namespace: ``~set_parameters``,
``~parameter_descriptions``, ``~parameter_updates``. As every dynamic_reconfigure server
does, it starts from ``~name`` where that parameter is set and writes the values in force
back to ``~name``.
"""

import math

import rospy
from dynamic_reconfigure.encoding import extract_params
from dynamic_reconfigure.server import Server

from sk_tracking.core.tuning import KINDS

#: Every parameter shares one level: a change to any is reported with this bit.
LEVEL = 1
_PY_TYPES = {'double': float, 'int': int}


class Description:
    """What ``dynamic_reconfigure.server.Server`` takes as its ``type`` (normally the
    module generated from a .cfg file): ``config_description``, ``defaults``, ``min``,
    ``max``, ``level``, ``type`` and ``all_level``, built from a list of Tunables.

    Raises:
        ValueError: a kind dynamic_reconfigure does not know here, a name given twice, or
            a value outside its own bounds.
    """

    def __init__(self, tunables):
        parameters, seen = [], set()
        for t in tunables:
            if t.kind not in KINDS:
                raise ValueError('%s: kind must be one of %s, got %r' % (t.name, ', '.join(KINDS), t.kind))
            if t.name in seen:
                raise ValueError('%s is listed twice' % t.name)
            seen.add(t.name)
            cast = _PY_TYPES[t.kind]
            low, high, value = cast(t.minimum), cast(t.maximum), cast(t.value)
            if not (math.isfinite(low) and math.isfinite(high) and low <= value <= high):
                raise ValueError('%s: value %r is outside [%r, %r]' % (t.name, value, low, high))
            parameters.append({'name': t.name, 'type': t.kind, 'default': value, 'level': LEVEL,
                               'description': t.description, 'min': low, 'max': high, 'edit_method': ''})
        self.config_description = {'name': 'Default', 'type': '', 'state': True, 'cstate': 'true', 'id': 0,
                                   'parent': 0, 'parameters': parameters, 'groups': []}
        params = extract_params(self.config_description)
        self.defaults = {p['name']: p['default'] for p in params}
        self.min = {p['name']: p['min'] for p in params}
        self.max = {p['name']: p['max'] for p in params}
        self.level = {p['name']: p['level'] for p in params}
        self.type = {p['name']: p['type'] for p in params}
        self.all_level = LEVEL


class ReconfigureServer:
    """A dynamic_reconfigure server in ``~`` that applies changes through the library.

    Args:
        tunables: list of ``sk_tracking.core.tuning.Tunable`` (the library's ``tunables()``).
        apply: callable ``dict name -> value`` -> dict of the values in force (the
            library's ``tune``); raises ValueError to refuse a change.
        current: callable -> dict of the values in force, for a refused change.
        lock: optional lock the library shares with the node's callbacks.
        what: the node's part, for log lines ("robot control").
    """

    def __init__(self, tunables, apply, current, lock=None, what='node'):
        self._kinds = {t.name: _PY_TYPES[t.kind] for t in tunables}
        self._apply, self._current, self._lock, self._what = apply, current, lock, what
        self.server = Server(Description(tunables), self._callback)

    def _callback(self, config, level):
        # The server hands over its whole configuration; the library gets only what
        # differs from the values in force, so its warnings name what was asked for.
        current = self._current()
        requested = {name: config[name] for name in self._kinds if config[name] != current.get(name)}
        in_force = current
        if requested:
            try:
                if self._lock is None:
                    in_force = self._apply(requested)
                else:
                    with self._lock:
                        in_force = self._apply(requested)
            except ValueError as exc:
                # The caller (dynparam, rqt) sees the values in force in the reply.
                rospy.logwarn('%s: live change refused: %s', self._what, exc)
                in_force = self._current()
        adjusted = {name: value for name, value in in_force.items() if value != config.get(name)}
        if adjusted:
            rospy.loginfo('%s: in force after the change: %s', self._what,
                          ', '.join('%s=%g' % item for item in sorted(adjusted.items())))
        for name, cast in self._kinds.items():
            config[name] = cast(in_force[name])
        return config
