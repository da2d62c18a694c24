"""Launch files that don't surprise (issue #15): every node clears its stale parameters,
every arg is documented with a real default, every demo can start perception, the
movers' default topics differ, record/train end without a death banner, rosrun is quiet."""

import glob
import os
import re
import signal
import socket
import subprocess
import time
import xml.etree.ElementTree as ET

import pytest
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAUNCH = os.path.join(ROOT, 'launch')
ALL = sorted(os.path.basename(p) for p in glob.glob(os.path.join(LAUNCH, '*.launch')))
#: args that have no sensible default: the launch cannot run without them.
REQUIRED_ARGS = {'csv', 'model'}
#: demo launch files: each can start perception itself.
DEMOS = ['arm_poses.launch', 'drone_control.launch', 'fall_detection.launch', 'fingertip_trajectory.launch',
         'hand_follower.launch', 'posture_control.launch', 'rccar.launch']
#: demos that move a base, and their Twist topic arg.
MOVERS = ['fall_detection.launch', 'rccar.launch', 'drone_control.launch']
DEADLINE_S = 300


def tree(name):
    return ET.parse(os.path.join(LAUNCH, name)).getroot()


def args_of(name):
    return {a.get('name'): a for a in tree(name).iter('arg') if a.get('value') is None}


def test_there_are_launch_files():
    assert len(ALL) >= 15 and set(DEMOS) <= set(ALL)


@pytest.mark.parametrize('name', ALL)
def test_every_node_clears_its_parameters(name):
    nodes = list(tree(name).iter('node'))
    bad = [n.get('name') for n in nodes if n.get('clear_params') != 'true']
    assert not bad, '%s: nodes without clear_params="true": %s' % (name, bad)


@pytest.mark.parametrize('name', ALL)
def test_every_arg_is_documented_and_has_a_real_default(name):
    args = args_of(name)
    assert not [n for n, a in args.items() if not a.get('doc')], 'undocumented args in %s' % name
    # roslaunch --ros-args lists an arg whose default is "" as "Required".
    assert not [n for n, a in args.items() if a.get('default') == ''], 'default="" in %s' % name
    assert not [n for n, a in args.items() if a.get('default') is None and n not in REQUIRED_ARGS]


@pytest.mark.system
@pytest.mark.parametrize('name', ALL)
def test_ros_args_lists_only_truly_required_args_and_no_undocumented_one(name):
    out = subprocess.run(['roslaunch', '--ros-args', os.path.join(LAUNCH, name)],
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert 'undocumented' not in out.stdout, out.stdout
    required = re.search(r'Required Arguments:\n((?:  .*\n)*)', out.stdout)
    names = set(re.findall(r'^  (\w+):', required.group(1), re.M)) if required else set()
    assert names <= REQUIRED_ARGS, out.stdout


@pytest.mark.parametrize('name', DEMOS)
def test_every_demo_can_start_perception_from_a_source_with_loop(name):
    args = args_of(name)
    assert {'perception', 'source', 'loop'} <= set(args), name
    assert args['perception'].get('default') == 'true'
    include = [i for i in tree(name).iter('include') if i.get('file', '').endswith('/mediapipe.launch')]
    assert include and include[0].get('if') == '$(arg perception)'
    passed = {a.get('name'): a.get('value') for a in include[0].iter('arg')}
    assert passed.get('source') == '$(arg source)' and passed.get('loop') == '$(arg loop)'


def test_no_launch_file_mentions_an_arg_it_does_not_have():
    text = open(os.path.join(LAUNCH, 'posture_control.launch')).read()
    assert 'with_publisher' not in text


def test_movers_default_to_distinct_own_cmd_vel_topics():
    topics = [args_of(name)['cmd_vel_topic'].get('default') for name in MOVERS]
    assert len(set(topics)) == len(topics), topics
    assert not {'cmd_vel', '/cmd_vel'} & set(topics)
    assert all(not t.startswith('/') for t in topics), 'relative, so a <group ns> moves them'


def dumped_params(name, *args):
    """The parameters ``roslaunch --dump-params`` says the launch file sets (no master needed)."""
    out = subprocess.run(['roslaunch', '--dump-params', os.path.join(LAUNCH, name)] + list(args),
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    return yaml.safe_load(out.stdout)


@pytest.mark.system
@pytest.mark.parametrize('name, arg, param', [
    ('mediapipe.launch', 'roi', '/mediapipe/roi'), ('mediapipe.launch', 'name', '/mediapipe/name'),
    ('mediapipe.launch', 'sync_topics', '/mediapipe/sync_topics'),
    ('mediapipe.launch', 'clock_sync_topics', '/mediapipe/clock_sync_topics'),
    ('sim.launch', 'stamped_cmd_topic', '/simulator/stamped_cmd_topic'),
    ('detect.launch', 'roi', '/mediapipe/roi'),
    ('detect.launch', 'clock_sync_topics', '/mediapipe/clock_sync_topics'),
    ('demo.launch', 'roi', '/mediapipe/roi')])
def test_a_none_arg_sets_no_parameter_and_a_value_is_passed_on(name, arg, param):
    """The node's own default applies for none (as for the old ""), a value reaches it."""
    extra = ['model:=m', 'video_time:=true'] if name in ('detect.launch', 'demo.launch') else []
    if name == 'sim.launch':
        extra = ['follow_clock:=true']
    assert param not in dumped_params(name, *extra)
    assert param not in dumped_params(name, arg + ':=', *extra), 'an empty value is none too'
    value = '10,20,30,40' if arg == 'roi' else 'a_topic'
    assert dumped_params(name, '%s:=%s' % (arg, value), *extra)[param] == value


@pytest.mark.system
def test_source_defaults_to_the_webcam_arg():
    for name in ('mediapipe.launch', 'detect.launch'):
        extra = ['model:=m'] if name == 'detect.launch' else []
        assert dumped_params(name, 'webcam:=/dev/video2', *extra)['/mediapipe/source'] == '/dev/video2'
        assert dumped_params(name, *extra)['/mediapipe/source'] == '0'


@pytest.mark.system
def test_robot_yaml_is_read_by_the_nodes_not_loaded_by_roslaunch():
    """roslaunch's <rosparam file> keeps the last of two equal keys; the nodes read it strictly."""
    texts = {n: open(os.path.join(LAUNCH, n)).read() for n in ALL}
    assert not [n for n, t in texts.items() if re.search(r'<rosparam[^>]*file="\$\(arg robot\)"', t)]
    for name, node in [('robot_control.launch', 'robot_control'), ('detect.launch', 'robot_control'),
                       ('demo.launch', 'robot_control'), ('demo.launch', 'demo_monitor')]:
        params = dumped_params(name, 'model:=m') if name != 'robot_control.launch' else dumped_params(name)
        assert params['/%s/robot_config' % node].endswith('.yaml'), (name, node)
        assert '/%s/timeout_s' % node not in params and '/%s/robot/timeout_s' % node not in params


@pytest.mark.system
def test_only_sim_time_launch_sets_use_sim_time_and_it_starts_the_restoring_node():
    """Every launch that sets /use_sim_time includes launch/sim_time.launch, which records
    the old value while roslaunch reads the file and starts the node that puts it back."""
    setters = [n for n in ALL if any(p.get('name') == '/use_sim_time' for p in tree(n).iter('param'))]
    assert setters == ['sim_time.launch']
    node = next(tree('sim_time.launch').iter('node'))
    assert node.get('type') == 'sim_time_restore.py' and node.get('name').startswith('$(anon ')
    params = {p.get('name'): p for p in node.iter('param')}
    assert params['previous'].get('command') == 'rosrun sk_tracking sim_time_restore.py --previous'
    for name, args in [('sim.launch', []), ('sim.launch', ['use_sim_time:=true']),
                       ('detect.launch', ['model:=m', 'video_time:=true']), ('operator.launch', ['video_time:=true']),
                       ('demo.launch', ['model:=m']), ('replay.launch', ['model:=m'])]:
        params = dumped_params(name, *args)
        restorers = [k for k in params if re.match(r'/sim_time_restore_\w+/previous$', k)]
        assert restorers, (name, args)
        for key in restorers:
            assert params[key].strip() in ('unset', 'unknown') or params[key].startswith('value:'), params[key]
            assert params[key.replace('/previous', '/value')] == params['/use_sim_time'], (name, args)
    assert '/use_sim_time' not in dumped_params('detect.launch', 'model:=m')  # wall-clock time: left alone


def test_demo_monitor_ends_the_demo_launch_without_being_required():
    monitor = [n for n in tree('demo.launch').iter('node') if n.get('name') == 'demo_monitor'][0]
    assert monitor.get('required') in (None, 'false')
    assert {p.get('name'): p.get('value') for p in monitor.iter('param')}.get('end_launch') == 'true'


def run(cmd, env, timeout_s=60):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s, env=env)


@pytest.mark.system
def test_rospack_and_rosrun_print_no_file_system_loop_warning():
    for cmd in (['rospack', 'find', 'sk_tracking'], ['rosrun', '--prefix', 'echo', 'sk_tracking', 'listener.py'],
                ['rosrun', 'sk_tracking', 'no_such_script_xyz']):
        out = run(cmd, dict(os.environ))
        assert 'File system loop' not in out.stderr + out.stdout, (cmd, out.stderr)
    found = run(['rosrun', '--prefix', 'echo', 'sk_tracking', 'listener.py'], dict(os.environ))
    assert found.returncode == 0 and found.stdout.strip().endswith('listener.py'), found


@pytest.fixture(scope='module')
def master():
    """A roscore of our own on a free port (other engineers run theirs beside it)."""
    with socket.socket() as s:
        s.bind(('localhost', 0))
        port = s.getsockname()[1]
    env = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    core = subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 60
    while run(['rosparam', 'get', '/rosdistro'], env, 30).returncode != 0:
        assert time.monotonic() < deadline, 'roscore did not come up'
        time.sleep(0.2)
    yield env
    os.killpg(core.pid, signal.SIGINT)
    core.wait(30)


@pytest.fixture(scope='module')
def recorded(master, tmp_path_factory):
    video = os.path.join(os.environ.get('SK_TRACKING_MEDIA', os.path.join(ROOT, '.cache', 'media')), 'sports2d_demo.mp4')
    if not os.path.exists(video):
        pytest.skip('registry media absent (make setup fetches sports2d_demo.mp4)')
    data = tmp_path_factory.mktemp('data')
    out = run(['roslaunch', 'sk_tracking', 'record.launch', 'source:=' + video, 'classes:=A,B',
               'samples_per_class:=8', 'countdown:=0.3', 'project:=t', 'data_dir:=%s' % data], master, DEADLINE_S)
    return out, data, video


@pytest.mark.system
def test_record_launch_ends_by_itself_with_no_death_banner_and_every_row(recorded):
    out, data, _ = recorded
    text = out.stdout + out.stderr
    assert out.returncode == 0, text[-3000:]
    assert 'REQUIRED process' not in text and 'has died' not in text, text[-3000:]
    rows = open(os.path.join(str(data), 't.csv')).read().splitlines()[1:]
    assert [r.split(',')[0] for r in rows].count('A') == 8 and len(rows) == 16


@pytest.mark.system
def test_train_launch_ends_with_no_death_banner(recorded, master):
    _, data, _ = recorded
    out = run(['roslaunch', 'sk_tracking', 'train.launch', 'csv:=t.csv', 'data_dir:=%s' % data], master, DEADLINE_S)
    text = out.stdout + out.stderr
    assert out.returncode == 0 and 'REQUIRED process' not in text, text[-3000:]
    assert os.path.exists(os.path.join(str(data), 'models', 't.skbundle'))
    # A refused dataset ends the launch too (one fatal line), instead of hanging.
    out = run(['roslaunch', 'sk_tracking', 'train.launch', 'csv:=missing.csv', 'data_dir:=%s' % data], master, 120)
    assert 'no such file' in out.stdout + out.stderr and 'REQUIRED process' not in out.stdout + out.stderr


@pytest.mark.system
def test_a_plain_publisher_launch_after_a_recording_does_not_record(recorded, master):
    _, _, video = recorded
    assert run(['rosparam', 'get', '/mediapipe/classes'], master).returncode == 0, 'record leaves its classes'
    launch = subprocess.Popen(['roslaunch', 'sk_tracking', 'mediapipe.launch', 'source:=' + video, 'loop:=true'],
                              env=master, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while run(['rosnode', 'list'], master).stdout.find('/mediapipe') < 0:
            assert time.monotonic() < deadline, 'the publisher never started'
            time.sleep(0.2)
        assert run(['rosparam', 'get', '/mediapipe/classes'], master).returncode != 0, 'stale classes kept'
    finally:
        os.killpg(launch.pid, signal.SIGINT)
        launch.wait(60)
