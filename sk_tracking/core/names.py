"""The one check of ROS names a parameter may hold: topics, TF frame ids and node names.

ROS 1 does not enforce its own naming rules: rospy warns about ``bad topic!`` and the
master then refuses to register it, which rospy logs as FATAL while the node keeps
running, deaf or mute (issue #26). So every parameter that names a topic, a frame or a
node is checked here, at start-up, and a bad one is a :class:`ParameterError`.

The rules (written out here: the library may not import rospy or rosgraph;
``test/test_names.py`` checks them against ``rosgraph.names``):

- a *topic* (graph resource) name: ``rosgraph.names.is_legal_name`` restricted to ASCII
  and without the spellings it lets through that resolve to something else: a letter,
  ``/`` or ``~`` first, then letters, digits, ``_`` and single ``/``; no trailing ``/``,
  no bare ``/``,
  ``~`` only as the first character and not followed by ``/`` (``~/x`` resolves to the
  global ``/x``), not empty (the empty name resolves to the namespace itself);
- a *frame id* (REP 105, tf2): a relative name of the same characters: no leading ``/``
  (tf2 refuses it), no ``~``, a letter first, no spaces;
- a *node* name (REP 144, ``rosgraph.names.is_legal_base_name``): a base name, a letter
  then letters, digits and ``_``.

A topic parameter may not name one of ROS's own topics (:data:`SYSTEM_TOPICS`): a
Twist on ``/clock`` (``cmd_vel_topics: [/clock]``) is a legal name and a broken graph.
"""

import re
from typing import Any, Optional, Sequence

from sk_tracking.core.config_files import brief

_GLOBAL_OR_RELATIVE = re.compile(r'(/[A-Za-z0-9_]+|[A-Za-z][A-Za-z0-9_]*)(/[A-Za-z0-9_]+)*\Z')
_PRIVATE_REST = re.compile(r'[A-Za-z0-9_]+(/[A-Za-z0-9_]+)*\Z')
_FRAME = re.compile(r'[A-Za-z][A-Za-z0-9_]*(/[A-Za-z0-9_]+)*\Z')
_BASE = re.compile(r'[A-Za-z][A-Za-z0-9_]*\Z')

TOPIC_RULE = ('a letter, "/" or "~" first, then letters, digits, "_" and single "/", '
              'no "/" at the end')
FRAME_RULE = 'a letter first, then letters, digits, "_" and single "/"; no leading "/" (tf2 refuses it)'
NODE_RULE = 'a letter first, then letters, digits and "_"'

#: Topics ROS itself (rosout, sim time, tf2, diagnostic_aggregator) owns: no parameter of ours names one.
SYSTEM_TOPICS = ('/clock', '/rosout', '/rosout_agg', '/tf', '/tf_static', '/diagnostics', '/diagnostics_agg',
                 '/diagnostics_toplevel_state')


def topic_name_problem(name: Any) -> Optional[str]:
    """Why ``name`` is not a legal ROS topic name for a node's parameter, or None when it is
    (:func:`legal_topic_problem`, and not one of ROS's own topics).

    Args:
        name: the value to check (anything: a parameter's value).

    Returns:
        None, or a phrase such as ``'bad topic!' is not a legal ROS topic name (...)``.
    """
    return legal_topic_problem(name) or system_topic_problem(name)


def legal_topic_problem(name: Any) -> Optional[str]:
    """Why ``name`` is not a legal ROS topic name, or None when it is (the name's spelling
    alone: a remap may name ROS's own topics, as ``/clock:=/simulator_clock`` does)."""
    if not isinstance(name, str):
        return 'a topic name must be a string, got %s' % brief(name)
    if name.startswith('~'):
        ok = _PRIVATE_REST.match(name[1:]) is not None
    else:
        ok = _GLOBAL_OR_RELATIVE.match(name) is not None
    if not ok:
        return '%s is not a legal ROS topic name (%s)' % (brief(name), TOPIC_RULE)
    return None


def system_topic_problem(resolved: Any) -> Optional[str]:
    """Why the (resolved, global) topic ``resolved`` may not be used, or None."""
    if resolved in SYSTEM_TOPICS:
        return '%s is a topic of ROS itself (%s), not one for this node' % (brief(resolved), ', '.join(SYSTEM_TOPICS))
    return None


def frame_id_problem(frame_id: Any) -> Optional[str]:
    """Why ``frame_id`` is not a legal TF frame id, or None when it is."""
    if not isinstance(frame_id, str):
        return 'a frame id must be a string, got %s' % brief(frame_id)
    if _FRAME.match(frame_id) is None:
        return '%s is not a legal TF frame id (%s)' % (brief(frame_id), FRAME_RULE)
    return None


def node_name_problem(name: Any) -> Optional[str]:
    """Why ``name`` is not a legal ROS node (base) name, or None when it is."""
    if not isinstance(name, str):
        return 'a node name must be a string, got %s' % brief(name)
    if _BASE.match(name) is None:
        return '%s is not a legal ROS node name (%s)' % (brief(name), NODE_RULE)
    return None


def command_line_problem(args: Sequence[str], ros_namespace: str = '') -> str:
    """The first bad name a node's command line (or ``ROS_NAMESPACE``) gives it, or ''.

    rospy takes ``__name:=bad name`` (a launch file's ``<node name="bad name">``) or a
    remap to ``bad topic!`` with a warning, then the master refuses every registration,
    each logged as FATAL while the node runs on (issue #26). Checked before
    ``rospy.init_node`` so that a bad name is one line.

    Args:
        args: the command line (``sys.argv[1:]``): ``__name:=``, ``__ns:=`` and remaps
            ``from:=to`` are checked; private parameters (``_x:=``) and the other special
            keys (``__log``, ``__ip``, ``__master``, ...) are not names.
        ros_namespace: the ``ROS_NAMESPACE`` environment variable.

    Returns:
        '' or one line naming the argument and the problem.
    """
    checks = []
    if ros_namespace:
        checks.append(('ROS_NAMESPACE=%s' % ros_namespace, _namespace_problem(ros_namespace)))
    for arg in args:
        if ':=' not in arg:
            continue
        key, value = arg.split(':=', 1)
        if key == '__name':
            checks.append((arg, node_name_problem(value)))
        elif key == '__ns':
            checks.append((arg, _namespace_problem(value)))
        elif not key.startswith('_'):
            # A remap may move a node off ROS's own topics (the simulator's
            # /clock:=/simulator_clock), never onto them (cmd_vel:=/clock).
            checks.append((arg, legal_topic_problem(key) or topic_name_problem(value)))
    for where, problem in checks:
        if problem:
            return '%s: %s' % (where, problem)
    return ''


def _namespace_problem(namespace: str) -> Optional[str]:
    namespace = namespace.rstrip('/') if namespace != '/' else namespace
    if namespace in ('', '/'):
        return None
    if namespace.startswith('~') or _GLOBAL_OR_RELATIVE.match(namespace) is None:
        return '%s is not a legal ROS namespace (%s)' % (brief(namespace), TOPIC_RULE)
    return None
