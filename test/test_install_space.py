"""``catkin_make install`` gives an install space that works without the source tree.

The devel space points back at the source tree, so a subpackage missing from setup.py
goes unnoticed there. This test builds a throw-away workspace whose ``src/sk_tracking``
links to this repository, installs it into a temporary prefix with the venv's python
(as tools/setup.sh builds the real workspace), then, in a clean environment where only
the install space's setup.bash is sourced and nothing points at the source tree, runs
``python -m sk_tracking --help`` and imports every installed node script's modules (the
simulator's ``sk_tracking.sim`` among them) without running their main.

Then what a user does with the install space (README, "In RViz"): every launch file and
the RViz config are installed; ``roslaunch sk_tracking demo.launch rviz:=true`` resolves
every node and file inside the install space (or Debian's ROS for rviz and
robot_state_publisher); and, under Xvfb, with a model recorded and trained by the installed
``python -m sk_tracking`` and a short performance of the registry video, the demo runs to
its end (every frame, exit 0) while RViz, started from the installed launch file with the
installed config, shows the robot, its path, the skeleton and the annotated image.
"""

import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest
import yaml

import media
import rviz_view

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

CHECK = r'''
import glob, json, os, runpy, sys
prefix = sys.argv[1]
import sk_tracking
scripts = {}
for script in sorted(glob.glob(os.path.join(prefix, 'lib', 'sk_tracking', '*.py'))):
    runpy.run_path(script, run_name='install_space_check')  # imports only; main() is not called
    scripts[os.path.basename(script)] = True
ours = {n: getattr(m, '__file__', None) or '' for n, m in list(sys.modules.items())
        if n == 'sk_tracking' or n.startswith('sk_tracking.')}
print(json.dumps({'package': sk_tracking.__file__, 'scripts': sorted(scripts),
                  'from_elsewhere': sorted(n for n, f in ours.items() if f and not f.startswith(prefix)),
                  'modules': sorted(ours)}))
'''


pytestmark = pytest.mark.system  # starts programs (ROS, Xvfb, commands): make test only, not make test-fast


def clean_env(tmp_path, **extra):
    """Only the venv's python and the system on PATH: no devel space, no PYTHONPATH."""
    env = {'PATH': os.path.dirname(sys.executable) + os.pathsep + '/usr/bin:/bin', 'HOME': str(tmp_path),
           'LANG': 'C.UTF-8', 'ROS_HOME': str(tmp_path / 'ros_home'), 'GLOG_minloglevel': '2',
           'MPLBACKEND': 'Agg'}
    env.update(extra)
    return env


@pytest.fixture(scope='module')
def install_space(tmp_path_factory):
    if shutil.which('catkin_make') is None:
        pytest.skip('catkin_make is not installed (make setup installs Debian catkin)')
    tmp = tmp_path_factory.mktemp('install_ws')
    src = tmp / 'ws' / 'src'
    src.mkdir(parents=True)
    os.symlink(ROOT, str(src / 'sk_tracking'))
    prefix = tmp / 'install'
    cmd = ['catkin_make', 'install', '-C', str(tmp / 'ws'), '--build', str(tmp / 'build'),
           '-DCATKIN_DEVEL_PREFIX=%s' % (tmp / 'devel'), '-DCMAKE_INSTALL_PREFIX=%s' % prefix,
           '-DPYTHON_EXECUTABLE=%s' % sys.executable, '-DCATKIN_ENABLE_TESTING=OFF']
    out = subprocess.run(cmd, env=clean_env(tmp), capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, (out.stdout + out.stderr)[-4000:]
    return tmp, prefix


def install_space_script(tmp, prefix, command):
    return 'source %s/setup.bash && cd %s && %s' % (prefix, tmp, command)


def in_install_space(tmp, prefix, command, timeout_s=300):
    """Runs ``command`` (bash) from a folder outside the repository with only the install space sourced."""
    return subprocess.run(['bash', '-c', install_space_script(tmp, prefix, command)], env=clean_env(tmp),
                          capture_output=True, text=True, timeout=timeout_s)


def test_the_install_space_holds_every_subpackage(install_space):
    _, prefix = install_space
    installed = os.path.join(str(prefix), 'lib', 'python3', 'dist-packages', 'sk_tracking')
    for folder, _, files in os.walk(os.path.join(ROOT, 'sk_tracking')):
        if '__init__.py' in files:
            rel = os.path.relpath(folder, os.path.join(ROOT, 'sk_tracking'))
            assert os.path.isfile(os.path.join(installed, rel, '__init__.py')), rel
    assert os.path.isfile(os.path.join(installed, 'msg', '__init__.py'))


def test_python_m_sk_tracking_runs_from_the_install_space(install_space):
    tmp, prefix = install_space
    out = in_install_space(tmp, prefix, 'echo "PYTHONPATH=$PYTHONPATH"; python -m sk_tracking --help')
    assert out.returncode == 0, out.stderr[-3000:]
    assert ROOT not in out.stdout.splitlines()[0]  # nothing leads back to the source tree
    assert 'usage: python -m sk_tracking' in out.stdout
    for command in ('train', 'predict', 'models', 'train-motion'):
        assert command in out.stdout


def test_every_node_script_imports_from_the_install_space(install_space):
    tmp, prefix = install_space
    check = tmp / 'check.py'
    check.write_text(CHECK)
    out = in_install_space(tmp, prefix, 'python %s %s' % (check, prefix))
    assert out.returncode == 0, out.stderr[-3000:]
    doc = json.loads(out.stdout.strip().splitlines()[-1])
    assert doc['package'].startswith(str(prefix))
    assert doc['from_elsewhere'] == []
    assert 'simulator.py' in doc['scripts'] and 'detector.py' in doc['scripts']
    assert len(doc['scripts']) == len([n for n in os.listdir(os.path.join(ROOT, 'scripts')) if n.endswith('.py')])
    assert any(m.startswith('sk_tracking.sim') for m in doc['modules'])


def test_robot_descriptions_work_from_the_install_space(install_space):
    """sim.launch's husky/ and xarm/robot_description commands and hand_follower.launch's urdf/pan_tilt.urdf,
    with only the install space sourced (meshes found through the installed pybullet_data)."""
    tmp, prefix = install_space
    out = in_install_space(tmp, prefix, 'roslaunch --dump-params sk_tracking sim.launch')
    assert out.returncode == 0, out.stderr[-3000:]
    params = yaml.safe_load(out.stdout)
    for name, root in (('/husky/robot_description', 'base_link'), ('/xarm/robot_description', 'link_base')):
        robot = ET.fromstring(params[name])
        meshes = [m.get('filename') for m in robot.iter('mesh')]
        assert meshes and all(os.path.isfile(m[len('file://'):]) for m in meshes), name
    out = in_install_space(tmp, prefix, 'roslaunch --dump-params sk_tracking hand_follower.launch')
    assert out.returncode == 0, out.stderr[-3000:]
    assert yaml.safe_load(out.stdout)['/pan_tilt/robot_description'].count('<joint ') == 4
    out = in_install_space(tmp, prefix, 'rospack find sk_tracking')
    assert out.stdout.strip().startswith(str(prefix))


def test_the_install_space_holds_every_launch_file_and_the_rviz_config(install_space):
    _, prefix = install_space
    share = os.path.join(str(prefix), 'share', 'sk_tracking')
    for name in os.listdir(os.path.join(ROOT, 'launch')):
        assert os.path.isfile(os.path.join(share, 'launch', name)), name
    with open(os.path.join(ROOT, 'rviz', 'sk_tracking.rviz')) as src, \
            open(os.path.join(share, 'rviz', 'sk_tracking.rviz')) as installed:
        assert installed.read() == src.read()


def test_demo_launch_with_rviz_resolves_every_node_and_file_in_the_install_space(install_space):
    tmp, prefix = install_space
    args = 'sk_tracking demo.launch rviz:=true model:=demo'
    out = in_install_space(tmp, prefix, 'roslaunch --files %s && echo NODES && roslaunch --nodes %s' % (args, args))
    assert out.returncode == 0, out.stderr[-3000:]
    files, nodes = out.stdout.split('NODES')
    files, nodes = files.split(), nodes.split()
    assert files and all(f.startswith(str(prefix)) for f in files), files
    assert os.path.join(str(prefix), 'share', 'sk_tracking', 'launch', 'rviz.launch') in files
    assert {'/rviz', '/odom_path', '/camera_frame', '/simulator', '/mediapipe', '/demo_monitor'} <= set(nodes)
    # sim_time.launch's restoring nodes have anonymous names, new in each roslaunch run (no
    # --args NAME for them): their script, which the launch also runs as a command, is installed
    anonymous = [n for n in nodes if n.startswith('/sim_time_restore_')]
    assert anonymous
    nodes = [n for n in nodes if n not in anonymous]
    out = in_install_space(tmp, prefix, 'rosrun --prefix echo sk_tracking sim_time_restore.py')
    assert out.returncode == 0 and out.stdout.split()[0].startswith(str(prefix)), (out.stdout, out.stderr[-2000:])
    commands = in_install_space(tmp, prefix, ' && '.join('roslaunch --args %s %s' % (n, args) for n in nodes))
    assert commands.returncode == 0, commands.stderr[-3000:]
    lines = commands.stdout.splitlines()
    assert len(lines) == len(nodes)
    for node, line in zip(nodes, lines):
        # a node in a namespace (husky/robot_state_publisher) starts with ROS_NAMESPACE=...
        executable = next(word for word in line.split() if not word.startswith('ROS_NAMESPACE='))
        assert os.access(executable, os.X_OK), (node, line)
        assert executable.startswith((str(prefix), '/usr/lib/')), (node, line)  # Debian's rviz, not the source tree
        assert ROOT not in line, (node, line)
    config = [line for node, line in zip(nodes, lines) if node == '/rviz'][0]
    installed_config = os.path.join(str(prefix), 'share', 'sk_tracking', 'rviz', 'sk_tracking.rviz')
    assert '-d %s' % installed_config in config and os.path.isfile(installed_config), config


@pytest.mark.skipif(rviz_view.available() is not None, reason=str(rviz_view.available()))
def test_demo_launch_with_rviz_runs_from_the_install_space_and_rviz_draws(install_space):
    tmp, prefix = install_space
    share = os.path.join(str(prefix), 'share', 'sk_tracking')
    video = media.registry('sports2d_demo.mp4')
    data = tmp / 'data'
    record = ('python -m sk_tracking record --source %s --roi %s --solution pose --labels %s/config/demo_labels.csv '
              '--project demo --data-dir %s && python -m sk_tracking train --csv %s/demo.csv --data-dir %s '
              '--no-progress' % (video, rviz_view.DEMO_ROI, share, data, data, data))
    trained = in_install_space(tmp, prefix, record, timeout_s=600)
    assert trained.returncode == 0, trained.stdout[-2000:] + trained.stderr[-2000:]
    # The installed performance names the video beside the source tree (.cache/media), which an
    # install space lacks: a user's own performance names it where it is. The first three
    # segments: arms down, arms up (the base drives), arms out (it turns).
    from sk_tracking.core.config_files import load_yaml
    performance = load_yaml(os.path.join(share, 'config', 'demo_performance.yaml'), 'performance')
    performance['video'] = video
    performance['segments'] = performance['segments'][:3]
    short = tmp / 'short_performance.yaml'
    short.write_text(json.dumps(performance))  # JSON is YAML
    from sk_tracking.perception.performance import load_performance
    n_frames = load_performance(str(short)).n_frames

    out_dir = tmp / 'demo_out'
    log = tmp / 'install_demo.log'
    with rviz_view.Xvfb() as screen:
        env = clean_env(tmp, DISPLAY=screen.display, **rviz_view.SOFTWARE_GL)
        command = ('exec roslaunch -p %d sk_tracking demo.launch rviz:=true model:=demo data_dir:=%s out_dir:=%s '
                   'performance:=%s' % (rviz_view.free_port(), data, out_dir, short))
        proc = rviz_view.start_launch(['bash', '-c', install_space_script(tmp, prefix, command)], env, log)
        try:
            seen = rviz_view.watch(screen, proc, 300, until_end=True)
        finally:
            code = rviz_view.stop(proc)
    if seen.window is not None:
        rviz_view.save_png(seen.window, str(tmp / 'install_last_shot.png'))
    assert code == 0, rviz_view.tail(log)
    summary = json.loads((out_dir / 'summary.json').read_text())
    assert summary['frames'] == n_frames + 1  # every frame, and the publisher's final "nobody"
    assert summary['distance_m'] > 0.5
    assert seen.drawn is not None, ('RViz did not show robot, path, skeleton and image (%d shots; the last with RViz '
                                    'on screen: %s)' % (seen.shots, seen.window_found))
