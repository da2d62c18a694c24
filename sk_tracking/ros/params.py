"""Parameter lookup for nodes, and the one way a node builds its configuration.

A node reads its own parameters (``~name``: :func:`private_lookup`). Only the original
project's documented global parameters are also read as ``/name`` when ``~name`` is not
set (:func:`lookup_with_globals`; :func:`lookup` reads every name so, for the nodes that
still use it). :func:`build_or_exit` turns any configuration error into one fatal line
and exit code 2.
"""

import os
import sys

import rospy

from sk_tracking.core import names
from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.params import MISSING, parameter_value_problem

__all__ = ['MISSING', 'build_or_exit', 'command_line_problem', 'init_node', 'lookup', 'lookup_with_globals',
           'private_lookup']

#: The exit code of a bad parameter or name.
BAD_CONFIGURATION = 2


def lookup(name):
    """The value of ``~name``, else of the original project's global ``/name``, else MISSING."""
    for key in ('~' + name, '/' + name):
        if rospy.has_param(key):
            return rospy.get_param(key)
    return MISSING


def private_lookup(name):
    """The value of ``~name`` or MISSING (for parameters the original project never had)."""
    key = '~' + name
    return rospy.get_param(key) if rospy.has_param(key) else MISSING


def lookup_with_globals(global_names):
    """A lookup of ``~name`` that falls back to the global ``/name`` only for ``global_names``.

    Args:
        global_names: the original project's documented global parameters the node reads
            (e.g. ``/webcam``); every other name is private only.

    Returns:
        callable name -> value or MISSING.
    """
    global_names = frozenset(global_names)

    def get(name):
        return lookup(name) if name in global_names else private_lookup(name)
    return get


def _one_line(exc):
    return ' '.join(line.strip() for line in str(exc).splitlines() if line.strip())


def build_or_exit(build, errors=(ConfigurationError,)):
    """Calls ``build()`` (a node's configuration, or the node) and returns what it returns.

    On one of ``errors`` (by default :class:`sk_tracking.core.errors.ConfigurationError`,
    the base of ``ParameterError`` and of every library error raised for a bad
    parameter or configuration file) it logs one fatal line naming the node, whose
    message names the parameter, and exits with status 2. In a program that is not a
    node (no ``rospy.init_node``: a tool a launch file runs with arguments) the line goes
    to stderr, naming the program.

    Args:
        build: callable without arguments.
        errors: the exception classes that mean a bad configuration.

    Raises:
        SystemExit: with code 2 after one of ``errors``.
    """
    try:
        return build()
    except errors as exc:
        if rospy.core.is_initialized():
            rospy.logfatal('%s: bad parameter: %s', rospy.get_name(), _one_line(exc))
        else:
            print('%s: bad parameter: %s' % (os.path.basename(sys.argv[0]), _one_line(exc)), file=sys.stderr)
        sys.exit(BAD_CONFIGURATION)


def _holds_null(value):
    if value is None:
        return True
    if isinstance(value, dict):
        return any(_holds_null(k) or _holds_null(v) for k, v in value.items())
    if isinstance(value, list):
        return any(_holds_null(v) for v in value)
    return False


def command_line_problem(argv):
    """Why the private parameters given on the command line (``_name:=value``) cannot be
    set, or ''.

    rospy reads each value as YAML and sends it to the parameter server, which cannot hold
    a null: ``_source:=topic:`` reads as ``{topic: null}`` and ``rospy.init_node`` ends in
    a TypeError traceback before the node can say anything. Nor can XML-RPC carry an
    integer beyond 32 bits or a NUL (:func:`sk_tracking.core.params.parameter_value_problem`;
    ``_stop_repeats:=2147483648`` was an OverflowError traceback, issue #26).
    """
    from rospy.client import load_command_line_node_params
    from rospy.exceptions import ROSInitException
    try:
        params = load_command_line_node_params(argv)
    except ROSInitException as exc:
        return _one_line(exc)
    for name, value in sorted(params.items()):
        if _holds_null(value):
            raw = next((a.split(':=', 1)[1] for a in argv if a.startswith('_%s:=' % name)), '')
            return ('parameter %s: %r reads as YAML with an empty (null) value, which a ROS parameter cannot '
                    'hold' % (name, raw))
        problem = parameter_value_problem(value)
        if problem:
            return 'parameter %s: %s' % (name, problem)
    return ''


def init_node(name, argv=None, **kwargs):
    """``rospy.init_node(name, ...)``, after checking the names and private parameters it would get.

    A bad node name (``__name:=``, a launch file's ``<node name=...>``), namespace
    (``__ns:=``, ``ROS_NAMESPACE``) or remap (:func:`sk_tracking.core.names.command_line_problem`;
    rospy would log a FATAL line per refused registration and keep running, issue #26),
    or a value rospy cannot set (see :func:`command_line_problem`) gets one line on stderr
    naming the node and the argument, and exit code 2, as any bad parameter does.

    Raises:
        SystemExit: with code 2 for such a name or value.
    """
    args = sys.argv if argv is None else argv
    problem = names.node_name_problem(name) or names.command_line_problem(args[1:],
                                                                         os.environ.get('ROS_NAMESPACE', ''))
    if problem:
        print('%s: bad name: %s' % (name, _one_line(problem)), file=sys.stderr)
        sys.exit(BAD_CONFIGURATION)
    problem = command_line_problem(args)
    if problem:
        print('%s: bad parameter: %s' % (name, problem), file=sys.stderr)
        sys.exit(BAD_CONFIGURATION)
    rospy.init_node(name, argv=argv, **kwargs)
