"""``catkin_make install`` gives an install space that works without the source tree.

The devel space points back at the source tree, so a subpackage missing from setup.py
goes unnoticed there. This test builds a throw-away workspace whose ``src/sk_tracking``
links to this repository, installs it into a temporary prefix with the venv's python
(as tools/setup.sh builds the real workspace), then, in a clean environment where only
the install space's setup.bash is sourced and nothing points at the source tree, runs
``python -m sk_tracking --help`` and imports every installed node script's modules (the
simulator's ``sk_tracking.sim`` among them) without running their main.
"""

import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest
import yaml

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


def clean_env(tmp_path):
    """Only the venv's python and the system on PATH: no devel space, no PYTHONPATH."""
    return {'PATH': os.path.dirname(sys.executable) + os.pathsep + '/usr/bin:/bin', 'HOME': str(tmp_path),
            'LANG': 'C.UTF-8', 'ROS_HOME': str(tmp_path / 'ros_home'), 'GLOG_minloglevel': '2',
            'MPLBACKEND': 'Agg'}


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


def in_install_space(tmp, prefix, command):
    """Runs ``command`` (bash) from a folder outside the repository with only the install space sourced."""
    script = 'source %s/setup.bash && cd %s && %s' % (prefix, tmp, command)
    return subprocess.run(['bash', '-c', script], env=clean_env(tmp), capture_output=True, text=True,
                          timeout=300)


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
    """sim.launch's robot_description command and hand_follower.launch's urdf/pan_tilt.urdf,
    with only the install space sourced (meshes found through the installed pybullet_data)."""
    tmp, prefix = install_space
    out = in_install_space(tmp, prefix, 'roslaunch --dump-params sk_tracking sim.launch')
    assert out.returncode == 0, out.stderr[-3000:]
    params = yaml.safe_load(out.stdout)
    for name, root in (('/robot_description', 'base_link'), ('/arm_description', 'link_base')):
        robot = ET.fromstring(params[name])
        meshes = [m.get('filename') for m in robot.iter('mesh')]
        assert meshes and all(os.path.isfile(m[len('file://'):]) for m in meshes), name
    out = in_install_space(tmp, prefix, 'roslaunch --dump-params sk_tracking hand_follower.launch')
    assert out.returncode == 0, out.stderr[-3000:]
    assert yaml.safe_load(out.stdout)['/robot_description'].count('<joint ') == 4
    out = in_install_space(tmp, prefix, 'rospack find sk_tracking')
    assert out.stdout.strip().startswith(str(prefix))
