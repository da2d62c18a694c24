"""/diagnostics named one way (issue #24 item 6): ``<node>: <what>`` with a real hardware_id.

The helper (sk_tracking.ros.diagnostics.status_name, check_hardware_id) and the perception
sources' hardware ids are unit-tested; a scan of every node and the ROS glue checks that
each status goes through the one helper, so no node can spell its name another way.
"""

import ast
import os
import re

import pytest

from sk_tracking.ros.diagnostics import (NAME_PATTERN, WHAT_PATTERN, DiagnosticsError, check_hardware_id,
                                         status_name)
from sk_tracking.ros.perception_node import source_hardware_id

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPTS = os.path.join(ROOT, 'scripts')
ROS_GLUE = os.path.join(ROOT, 'sk_tracking', 'ros')
HELPER = os.path.join(ROS_GLUE, 'diagnostics.py')


@pytest.mark.parametrize('node, what, name', [
    ('/mediapipe', 'perception', 'mediapipe: perception'),
    ('/robot_control', 'velocity output', 'robot_control: velocity output'),
    ('/robot1/cmd_vel_mux', 'velocity mux', 'robot1/cmd_vel_mux: velocity mux'),
])
def test_status_names_are_the_node_without_its_slash_then_lower_case_words(node, what, name):
    assert status_name(what, node) == name
    assert NAME_PATTERN.match(name)


@pytest.mark.parametrize('what', ['Perception', 'robot_control', 'velocity  output', ' velocity', '', 'a: b', None])
def test_other_spellings_are_refused(what):
    with pytest.raises(DiagnosticsError, match='lower-case words'):
        status_name(what, '/node')


@pytest.mark.parametrize('name', ['/mediapipe: perception', 'robot_control: robot_control', 'mediapipe:perception',
                                  'mediapipe: Perception'])
def test_the_pattern_refuses_the_old_spellings(name):
    assert not NAME_PATTERN.match(name)


@pytest.mark.parametrize('hardware_id', ['none', 'None', '', '  ', None])
def test_an_empty_hardware_id_is_refused(hardware_id):
    with pytest.raises(DiagnosticsError, match='hardware_id'):
        check_hardware_id(hardware_id)


@pytest.mark.parametrize('description, hardware_id', [
    ('camera 0', 'camera 0'),
    ('camera /dev/video2', 'camera /dev/video2'),
    ('video /some/where/clips/wave.mp4', 'video wave.mp4'),
    ('images /some/where/frames/', 'images frames'),
    ('image topic /camera/image_raw', 'image topic /camera/image_raw'),
])
def test_a_source_is_named_by_its_device_file_or_topic(description, hardware_id):
    assert source_hardware_id(description) == hardware_id
    assert check_hardware_id(source_hardware_id(description))


def sources():
    files = [os.path.join(SCRIPTS, f) for f in sorted(os.listdir(SCRIPTS))]
    files += [os.path.join(ROS_GLUE, f) for f in sorted(os.listdir(ROS_GLUE)) if f.endswith('.py')]
    for path in files:
        with open(path) as f:
            yield path, f.read()


def test_only_the_helper_builds_statuses_or_publishes_diagnostics():
    # A node that made its own DiagnosticStatus or /diagnostics publisher could name it any way.
    forbidden = re.compile(r"DiagnosticStatus\(|DiagnosticArray\b|['\"]/diagnostics['\"]|diagnostic_updater\.Updater")
    offenders = [os.path.relpath(path, ROOT) for path, text in sources()
                 if path != HELPER and forbidden.search(text)]
    assert offenders == []


def diagnostics_calls(text):
    """Every ``Diagnostics(...)`` call in a source text: (task names, has a hardware_id)."""
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Call) and getattr(node.func, 'id', getattr(node.func, 'attr', '')) == 'Diagnostics':
            tasks = node.args[0] if node.args else None
            names = [t.elts[0].value for t in getattr(tasks, 'elts', [])
                     if isinstance(t, ast.Tuple) and isinstance(t.elts[0], ast.Constant)]
            yield names, len(node.args) >= 2 or any(k.arg == 'hardware_id' for k in node.keywords)


def test_every_node_that_reports_uses_the_helper_with_a_hardware_id_and_a_good_name():
    reporting = []
    for path, text in sources():
        if path == HELPER:
            continue
        for names, has_hardware_id in diagnostics_calls(text):
            reporting.append(os.path.basename(path))
            assert has_hardware_id, '%s: Diagnostics(...) without a hardware_id' % path
            assert names, '%s: Diagnostics(...) tasks are not written as [(name, status_fn)]' % path
            for what in names:
                assert WHAT_PATTERN.match(what), '%s: status %r is not lower-case words' % (path, what)
    nodes = {os.path.basename(p) for p, text in sources() if p.startswith(SCRIPTS)
             and re.search(r'\bDiagnostics\(|start_perception_diagnostics\(', text)}
    assert {'holistic_publisher.py', 'operator_publisher.py', 'robot_control.py', 'cmd_vel_mux.py', 'detector.py',
            'simulator.py'} <= nodes
    assert {'robot_control.py', 'cmd_vel_mux.py', 'detector.py', 'simulator.py', 'perception_node.py'} <= set(reporting)
