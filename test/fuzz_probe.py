#!/usr/bin/env python3
"""Runs a node script, recording each private parameter it asks for (fuzz_nodes.parameters_of).

``fuzz_probe.py SCRIPT ARGS...``: every ``rospy.has_param('~name')`` (how
``sk_tracking.ros.params`` reads a parameter) appends ``name`` to the file named by
``SK_FUZZ_PARAM_LOG``; then the script runs as ``__main__``.
"""

import os
import runpy
import sys

import rospy

_LOG = open(os.environ['SK_FUZZ_PARAM_LOG'], 'a', buffering=1)
_has_param = rospy.has_param


def _recording_has_param(name):
    if isinstance(name, str) and name.startswith('~'):
        _LOG.write(name[1:] + '\n')
    return _has_param(name)


rospy.has_param = _recording_has_param
script = sys.argv[1]
sys.argv = sys.argv[1:]
sys.path.insert(0, os.path.dirname(script))
runpy.run_path(script, run_name='__main__')
