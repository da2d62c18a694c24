"""Launch files started together do not clash (issue #24 item 4).

Every combination the README starts together (and the obvious ones) is checked twice:

- on paper, for all of them: ``roslaunch --nodes`` and ``--dump-params`` of each file
  give no node name to two of them, no parameter two different values, and every robot
  description lives in its robot's namespace (``husky/``, ``xarm/``, ``pan_tilt/``);
- for real, for those that start without a camera: on one master of the test's own, each
  launch file in its own roslaunch, one after the other as a user starts them from two
  terminals; once every node of the last is up, every node of the earlier ones is still
  the process it was (a node registering a name another holds takes it over, and the
  master then names the newer process: a changed pid is the clash, seen without waiting
  for the older one to die), no roslaunch saw a process end or printed "new node
  registered with same name", each robot's description is the one its launch set, and
  each robot_state_publisher answers.
"""

import functools
import json
import os
import re

import pytest

import media
from launch_helpers import DUPLICATE_NAME, START_DEADLINE_S, Launch, Master
from ros_helpers import wait_for

#: roslaunch reads the files (and runs their commands); roscore and roslaunch processes.
pytestmark = pytest.mark.system

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAUNCH = os.path.join(ROOT, 'launch')

#: Launch files started together: the README's combinations and the obvious ones. A demo
#: whose landmarks another launch already publishes gets perception:=false, as the README
#: says; ``model:=m`` stands for a trained bundle (on paper only).
COMBINATIONS = {
    # the issue's: the pan-tilt's model was replaced by the Husky's
    'sim+hand_follower': [('sim.launch',), ('hand_follower.launch', 'perception:=false')],
    'sim+hand_follower_with_perception': [('sim.launch',), ('hand_follower.launch',)],
    # README "In RViz": the demo with rviz:=false and rviz.launch camera:=true beside it
    'rviz+demo': [('rviz.launch', 'camera:=true'), ('demo.launch', 'model:=m')],
    'demo+hand_follower': [('demo.launch', 'model:=m'), ('hand_follower.launch', 'perception:=false')],
    'two_demos_one_base+hand_follower': [('two_demos_one_base.launch', 'perception:=false'),
                                         ('hand_follower.launch', 'perception:=false')],
    # README "Two demos, one base": trained gestures instead, posture:=false and detector.launch on `gesture`
    'two_demos_one_base+detector': [('two_demos_one_base.launch', 'posture:=false'),
                                    ('detector.launch', 'model:=m')],
    'two_demos_one_base+arm_poses': [('two_demos_one_base.launch',), ('arm_poses.launch', 'perception:=false')],
    # README "Operators": operator.launch, then detector.launch and robot_control.launch unchanged
    'operator+robot_control': [('operator.launch',), ('robot_control.launch',)],
    'operator+detector+robot_control': [('operator.launch',), ('detector.launch', 'model:=m'),
                                        ('robot_control.launch',)],
    # README "Detector node": the holistic publisher beside it
    'mediapipe+detector': [('mediapipe.launch',), ('detector.launch', 'model:=m')],
    # README "Motion gestures": mediapipe.launch solution:=hands, then motion_detector.launch
    'mediapipe+motion_detector': [('mediapipe.launch', 'solution:=hands'), ('motion_detector.launch', 'model:=m')],
    'motion_detector+robot_control': [('motion_detector.launch', 'model:=m'), ('robot_control.launch',)],
    # README "posture_control": Gesture on `gesture`, so robot_control drives the base
    'posture_control+robot_control': [('posture_control.launch',), ('robot_control.launch',)],
    'sim+robot_control': [('sim.launch',), ('robot_control.launch',)],
    'sim+arm_poses': [('sim.launch',), ('arm_poses.launch',)],
    'sim+drone_control': [('sim.launch',), ('drone_control.launch',)],
    'sim+fall_detection': [('sim.launch',), ('fall_detection.launch', 'cmd_vel_topic:=cmd_vel')],
    'sim+rccar': [('sim.launch',), ('rccar.launch', 'cmd_vel_topic:=cmd_vel')],
    'hand_follower+fingertip_trajectory': [('hand_follower.launch',),
                                           ('fingertip_trajectory.launch', 'perception:=false')],
    'hand_follower+drone_control': [('hand_follower.launch',), ('drone_control.launch', 'perception:=false')],
    'fall_detection+posture_control': [('fall_detection.launch',), ('posture_control.launch', 'perception:=false')],
}

#: The combinations started for real: no camera (the perception nodes read the registry
#: video, looped), no model but the demo's (trained here on synthetic poses).
LIVE = ['sim+hand_follower', 'two_demos_one_base+hand_follower', 'operator+robot_control', 'rviz+demo']
#: A name roslaunch makes unique itself ($(anon ...)): never a clash.
ANONYMOUS = re.compile(r'/sim_time_restore_')


@functools.lru_cache(maxsize=None)
def plan(launch, *args):
    """(node names, parameters) the launch file starts and sets, as roslaunch reads it
    (``--nodes`` and ``--dump-params``, in this process: no master needed)."""
    import roslaunch.config
    import roslaunch.xmlloader
    config = roslaunch.config.load_config_default([(os.path.join(LAUNCH, launch), list(args))], None,
                                                  loader=roslaunch.xmlloader.XmlLoader(), assign_machines=False)
    names = {(n.namespace.rstrip('/') + '/' + n.name) for n in config.nodes}
    params = {k: p.value for k, p in config.params.items() if not k.startswith('/roslaunch/')}
    return ({n for n in names if not ANONYMOUS.search(n)},
            {k: v for k, v in params.items() if not ANONYMOUS.search(k)})


def descriptions(params):
    return {k: v for k, v in params.items() if k.endswith('robot_description') or k.endswith('_description')}


@pytest.mark.parametrize('combination', sorted(COMBINATIONS))
def test_on_paper_no_node_name_twice_no_parameter_two_values(combination):
    plans = [(' '.join(launch), plan(*launch)) for launch in COMBINATIONS[combination]]
    for i, (a, (nodes_a, params_a)) in enumerate(plans):
        for b, (nodes_b, params_b) in plans[i + 1:]:
            assert not nodes_a & nodes_b, '%s and %s both start %s' % (a, b, sorted(nodes_a & nodes_b))
            differ = sorted(k for k in set(params_a) & set(params_b) if params_a[k] != params_b[k])
            assert not differ, '%s and %s set %s to different values' % (a, b, differ)
    for name, (_nodes, params) in plans:
        for key in descriptions(params):
            # husky/robot_description, not /robot_description or /arm_description
            assert re.fullmatch(r'/(husky|xarm|pan_tilt)/robot_description', key), (name, key)


def test_every_robot_description_and_state_publisher_is_in_its_robots_namespace():
    robots = {}
    for launch in ('sim.launch', 'hand_follower.launch', 'demo.launch', 'two_demos_one_base.launch'):
        args = ('model:=m',) if launch == 'demo.launch' else ()
        nodes, params = plan(launch, *args)
        for key in descriptions(params):
            robots.setdefault(key.split('/')[1], set()).add(key)
        assert {n for n in nodes if n.endswith('state_publisher')} <= {
            '/%s/robot_state_publisher' % r for r in ('husky', 'xarm', 'pan_tilt')}, (launch, nodes)
    assert sorted(robots) == ['husky', 'pan_tilt', 'xarm']
    assert robots == {r: {'/%s/robot_description' % r} for r in robots}


# --- started for real ---------------------------------------------------------------------

@pytest.fixture(scope='module')
def master(tmp_path_factory):
    with Master(tmp_path_factory.mktemp('ros_home')) as m:
        yield m


@pytest.fixture(scope='module')
def demo_files(tmp_path_factory):
    """The demo's inputs: a bundle trained on synthetic poses, its action map, and the
    performance of the registry video with its drive segments three times over (the demo
    must still run while the test looks)."""
    video = media.registry('sports2d_demo.mp4')
    from faults_replay_node import MODEL, train_bundle
    from sk_tracking.core.config_files import load_yaml
    data = tmp_path_factory.mktemp('pairs_data')
    actions = train_bundle(str(data))
    performance = load_yaml(os.path.join(ROOT, 'config', 'demo_performance.yaml'), 'performance')
    performance['video'] = video
    first, drive, rest = performance['segments'][:1], performance['segments'][1:4], performance['segments'][4:]
    performance['segments'] = first + drive * 3 + rest
    path = data / 'performance.yaml'
    path.write_text(json.dumps(performance))  # JSON is YAML
    return ['model:=' + MODEL, 'data_dir:=%s' % data, 'actions:=' + actions, 'performance:=%s' % path,
            'out_dir:=%s' % (data / 'demo')]


def live_args(launch, args, request):
    """The combination's args, with what a run without a camera or a model needs: the
    operator's perception reads the registry video, looped; the demo gets its inputs."""
    args = list(args)
    if launch == 'operator.launch':
        args += ['source:=' + media.registry('sports2d_demo.mp4'), 'loop:=true']
    if launch == 'demo.launch':
        args = [a for a in args if not a.startswith('model:=')] + request.getfixturevalue('demo_files')
    return args


@pytest.mark.parametrize('combination', LIVE)
def test_started_together_no_node_is_replaced_and_every_robot_keeps_its_model(combination, master, tmp_path,
                                                                               request):
    env = screen = None
    if any(launch[0] == 'rviz.launch' for launch in COMBINATIONS[combination]):
        import rviz_view
        if rviz_view.available() is not None:
            pytest.skip(rviz_view.available())
        screen = rviz_view.Xvfb().__enter__()
        env = screen.env(master.env)
        env.update(GLOG_minloglevel='2', MPLBACKEND='Agg')
    launches, pids = [], {}

    def clashes():
        """Nodes of the earlier launches now another process, and processes that ended."""
        changed = sorted(n for n, pid in pids.items() if master.pid_of(n) != pid)
        ended = sorted(name for started, _nodes in launches for name in started.processes()[1])
        return changed, ended

    def report():
        return '\n'.join('--- %r\n%s' % (started, started.tail(1500)) for started, _nodes in launches)

    try:
        for i, (launch, *args) in enumerate(COMBINATIONS[combination]):
            args = live_args(launch, args, request)
            nodes = plan(launch, *args)[0]
            started = Launch(master, tmp_path / ('%d_%s.log' % (i, launch)), 'sk_tracking', launch, *args, env=env)
            launches.append((started, nodes))

            def state():
                gone = started.proc.poll() is not None
                return gone, sorted(n for n in nodes if not master.alive(n)), clashes()
            gone, missing, (changed, ended) = wait_for(
                state, lambda st: st[0] or not st[1] or st[2] != ([], []), timeout_s=START_DEADLINE_S,
                what='the nodes of %r' % started)
            # An earlier launch's node that is now another process lost its name to a newer one.
            assert not changed, 'replaced by a node of the same name: %s\n%s' % (changed, report())
            assert not ended, 'processes ended: %s\n%s' % (ended, report())
            assert not gone and not missing, 'not up: %s\n%s' % (missing, report())
            pids.update({n: master.pid_of(n) for n in nodes})
        assert clashes() == ([], []), report()
        for started, _nodes in launches:
            assert DUPLICATE_NAME not in started.output(), report()
        for (launch, *args) in COMBINATIONS[combination]:
            for key, text in descriptions(plan(launch, *live_args(launch, args, request))[1]).items():
                assert master.has_param(key) and master.get_param(key) == text, '%s of %s replaced' % (key, launch)
        publishers = [n for n in pids if n.endswith('/robot_state_publisher')]
        assert all(master.alive(n) for n in publishers), publishers
    finally:
        for started, _nodes in reversed(launches):
            started.stop()
        if screen is not None:
            screen.__exit__(None, None, None)
