"""The package's imports follow the architecture: each part imports only the parts below it.

The house (README, "Inside the library"): ``core`` at the bottom; ``perception`` on it;
``data``, ``rules`` and ``people`` on perception; ``learning`` on data; ``motion`` on
learning; ``control`` on rules and learning; ``sim`` on control; ``viz`` (what viewers are
fed) on core; ``ros``, ``commands`` and
``bench`` on top, with ``nodes`` (the index of every node's parameter declaration). Every import is counted, also those inside functions, so a late import
cannot hide an arrow running back up.
"""

import ast
import os

import pytest

ROOT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'sk_tracking')

#: Each part and the parts it may import (besides itself).
ALLOWED = {
    'core': set(),
    'perception': {'core'},
    'data': {'core', 'perception'},
    'rules': {'core', 'perception'},
    'people': {'core', 'perception'},
    'learning': {'core', 'perception', 'data'},
    'motion': {'core', 'perception', 'data', 'learning'},
    'control': {'core', 'perception', 'rules', 'learning'},
    'demo': {'core'},
    'sim': {'core', 'control'},
    'viz': {'core'},
    'ros': {'core', 'perception', 'people', 'data', 'rules', 'learning', 'motion', 'control', 'demo', 'sim', 'viz'},
    'commands': {'core', 'perception', 'people', 'data', 'rules', 'learning', 'motion', 'control'},
    'bench': {'core', 'perception', 'people', 'data', 'rules', 'learning', 'motion', 'control'},
    'cli': {'commands'},
    # The index of every node's parameter declaration (docs and launch-file checks).
    'nodes': {'core', 'perception', 'people', 'data', 'rules', 'learning', 'motion', 'control', 'demo', 'sim',
              'viz'},
    '__main__': {'cli'},
    '__init__': set(),
}
#: Parts that may talk to ROS.
ROS_PARTS = {'ros'}


def modules():
    for folder, _, files in os.walk(ROOT):
        for name in sorted(files):
            if name.endswith('.py'):
                path = os.path.join(folder, name)
                rel = os.path.relpath(path, ROOT)
                part = rel.split(os.sep)[0][:-3] if os.sep not in rel else rel.split(os.sep)[0]
                yield part, rel, path


def imports_of(path):
    with open(path) as f:
        tree = ast.parse(f.read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield node.lineno, alias.name
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module == 'sk_tracking':
                for alias in node.names:
                    yield node.lineno, 'sk_tracking.' + alias.name
            else:
                yield node.lineno, node.module


def arrows():
    for part, rel, path in modules():
        for line, name in imports_of(path):
            yield part, rel, line, name


def test_every_module_belongs_to_a_known_part():
    parts = {part for part, _, _ in modules()}
    assert parts <= set(ALLOWED), sorted(parts - set(ALLOWED))
    assert {'core', 'perception', 'data', 'learning', 'motion', 'rules', 'control'} <= parts


def test_no_import_runs_back_up_the_house():
    wrong = []
    for part, rel, line, name in arrows():
        if not name.startswith('sk_tracking.'):
            continue
        target = name.split('.')[1]
        if target == 'msg':
            target = 'ros'  # generated messages are ROS
        if target != part and target not in ALLOWED[part]:
            wrong.append('%s:%d imports %s (%s may use %s)' % (rel, line, name, part,
                                                              ', '.join(sorted(ALLOWED[part])) or 'nothing'))
    assert not wrong, '\n'.join(wrong)


def test_only_the_ros_part_imports_rospy():
    wrong = ['%s:%d imports %s' % (rel, line, name) for part, rel, line, name in arrows()
             if part not in ROS_PARTS and name.split('.')[0] in ('rospy', 'rosgraph', 'roslaunch', 'sensor_msgs',
                                                                'geometry_msgs', 'std_msgs', 'nav_msgs')]
    assert not wrong, '\n'.join(wrong)


def test_the_allowed_graph_has_no_cycle():
    state = {}

    def visit(part, trail):
        if state.get(part) == 'open':
            pytest.fail('cycle: %s' % ' -> '.join(trail + [part]))
        if state.get(part) == 'done':
            return
        state[part] = 'open'
        for below in ALLOWED[part]:
            visit(below, trail + [part])
        state[part] = 'done'

    for part in ALLOWED:
        visit(part, [])


def module_name(path):
    """'sk_tracking.perception.sources' of .../sk_tracking/perception/sources.py (a package: its __init__)."""
    rel = os.path.relpath(path, os.path.dirname(ROOT))[:-3].split(os.sep)
    return '.'.join(rel[:-1] if rel[-1] == '__init__' else rel)


def module_graph():
    """{module: {modules of the package it imports}}, every import counted (late ones too)."""
    paths = {module_name(path): path for _, _, path in modules()}
    graph = {}
    for name, path in paths.items():
        targets = graph.setdefault(name, set())
        with open(path) as f:
            tree = ast.parse(f.read(), path)
        for node in ast.walk(tree):
            found = []
            if isinstance(node, ast.Import):
                found = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                # `from sk_tracking.perception import sources` imports the module sources.
                found = [node.module + '.' + alias.name for alias in node.names] + [node.module]
            for target in found:
                while target and target not in paths:
                    target = target.rpartition('.')[0]
                if target and target != name and target.startswith('sk_tracking.'):
                    targets.add(target)
    return graph


def find_cycle(graph):
    """One import cycle as a list of modules (first == last), or None."""
    state = {}
    for start in sorted(graph):
        if start in state:
            continue
        stack = [(start, iter(sorted(graph[start])))]
        trail = [start]
        state[start] = 'open'
        while stack:
            name, below = stack[-1]
            nxt = next(below, None)
            if nxt is None:
                state[name] = 'done'
                stack.pop()
                trail.pop()
            elif state.get(nxt) == 'open':
                return trail[trail.index(nxt):] + [nxt]
            elif nxt not in state:
                state[nxt] = 'open'
                stack.append((nxt, iter(sorted(graph.get(nxt, ())))))
                trail.append(nxt)
    return None


def test_no_module_imports_itself_through_others():
    """No import cycle between modules (sources and performance were one: the source
    factory knew a subclass of its own base; the registry of sources broke it)."""
    cycle = find_cycle(module_graph())
    assert cycle is None, 'import cycle: ' + ' -> '.join(cycle)


def test_the_cycle_check_sees_a_cycle():
    assert find_cycle({'a': {'b'}, 'b': {'c'}, 'c': {'a'}, 'd': set()}) == ['a', 'b', 'c', 'a']
    assert find_cycle({'a': {'b'}, 'b': set()}) is None


def test_rosbag_is_read_in_one_place():
    """sk_tracking.data.bags is the one rosbag reader (the commands and the bag: source use it)."""
    readers = sorted({rel for _, rel, _, name in arrows() if name.split('.')[0] == 'rosbag'})
    assert readers == [os.path.join('data', 'bags.py')], readers


def test_the_checker_sees_an_upward_import(tmp_path, monkeypatch):
    """A late import of control from perception is caught (the checker is not blind)."""
    fake = tmp_path / 'sk_tracking' / 'perception'
    fake.mkdir(parents=True)
    (fake / 'bad.py').write_text('def f():\n    from sk_tracking.control import robot_control\n')
    monkeypatch.setattr(__import__(__name__), 'ROOT', str(tmp_path / 'sk_tracking'))
    with pytest.raises(AssertionError, match='perception/bad.py:2 imports sk_tracking.control'):
        test_no_import_runs_back_up_the_house()
