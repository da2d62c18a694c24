"""rosdep can install sk_tracking's dependencies: every package.xml key resolves to a Debian
bookworm package that exists, the Python libraries are declared, the pip-only ones are
listed where users look, and catkin_lint reports no error.

Offline: rosdep's usual sources are on GitHub, unreachable here. The check points rosdep
at Debian's own ROS key file (/usr/share/python3-rosdep2/debian.yaml, package
python3-rosdep2) and at tools/rosdep-python.yaml (the rosdistro python.yaml keys this
package uses), with an empty local rosdistro index."""

import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEBIAN_KEYS = '/usr/share/python3-rosdep2/debian.yaml'
#: import name -> the rosdep key that provides it.
PYTHON_KEYS = {'yaml': 'python3-yaml', 'numpy': 'python3-numpy', 'cv2': 'python3-opencv',
               'sklearn': 'python3-sklearn', 'scipy': 'python3-scipy', 'pandas': 'python3-pandas',
               'matplotlib': 'python3-matplotlib', 'tqdm': 'python3-tqdm', 'rosgraph_msgs': 'rosgraph_msgs',
               'PIL': 'python3-pil'}
#: Debian package -> module the venv provides instead (requirements.txt pins it).
VENV_PROVIDED = {'python3-sklearn': 'sklearn', 'python3-scipy': 'scipy', 'python3-pandas': 'pandas',
                 'python3-matplotlib': 'matplotlib', 'python3-tqdm': 'tqdm', 'python3-pytest': 'pytest',
                 'python3-pil': 'PIL'}
PIP_ONLY = ('mediapipe', 'tflite-runtime', 'pybullet', 'skops', 'simple-pid', 'bezier')

pytestmark = [pytest.mark.system, pytest.mark.skipif(not (shutil.which('rosdep') and os.path.exists(DEBIAN_KEYS)),
                                reason='python3-rosdep2 not installed (tools/apt-packages.txt; make setup)')]


def package_keys():
    root = ET.parse(os.path.join(ROOT, 'package.xml')).getroot()
    return {e.text.strip() for e in root if e.tag.endswith('depend')}


@pytest.fixture(scope='module')
def rosdep_env(tmp_path_factory):
    tmp = tmp_path_factory.mktemp('rosdep')
    sources = tmp / 'sources.list.d'
    sources.mkdir()
    (sources / '10-debian.list').write_text('yaml file://%s\n' % DEBIAN_KEYS)
    (sources / '20-python.list').write_text('yaml file://%s\n' % os.path.join(ROOT, 'tools', 'rosdep-python.yaml'))
    (tmp / 'index-v4.yaml').write_text('%YAML 1.1\n---\ndistributions: {}\ntype: index\nversion: 4\n')
    env = dict(os.environ, ROSDEP_SOURCE_PATH=str(sources), ROS_HOME=str(tmp / 'home'),
               ROSDISTRO_INDEX_URL='file://%s' % (tmp / 'index-v4.yaml'))
    env.pop('ROS_DISTRO', None)
    out = subprocess.run(['rosdep', 'update'], capture_output=True, text=True, timeout=120, env=env)
    assert out.returncode == 0, out.stdout + out.stderr
    return env


def rosdep(env, *args):
    return subprocess.run(['rosdep'] + list(args) + ['--from-paths', ROOT, '--ignore-src', '--os=debian:bookworm'],
                          capture_output=True, text=True, timeout=120, env=env)


def test_package_xml_declares_every_python_dependency_with_a_key():
    missing = {key for key in PYTHON_KEYS.values() if key not in package_keys()}
    assert not missing, 'package.xml lacks %s' % sorted(missing)


def test_every_key_resolves_and_rosdep_would_install_real_debian_packages(rosdep_env):
    out = rosdep(rosdep_env, 'install', '--simulate', '-y')
    assert out.returncode == 0 and 'Cannot locate rosdep definition' not in out.stderr, out.stdout + out.stderr
    would = re.findall(r'apt-get install -y (\S+)', out.stdout)
    for pkg in would:
        policy = subprocess.run(['apt-cache', 'policy', pkg], capture_output=True, text=True, timeout=60).stdout
        assert 'Candidate:' in policy and 'Candidate: (none)' not in policy, pkg


def test_rosdep_check_misses_only_what_the_venv_or_no_python_user_needs(rosdep_env):
    out = rosdep(rosdep_env, 'check')
    assert 'Cannot locate rosdep definition' not in out.stdout + out.stderr, out.stdout + out.stderr
    missing = re.findall(r'^apt\t(\S+)', out.stdout, re.M)
    for pkg in missing:
        if pkg.startswith(('lib', 'ros-')):
            continue  # C++ headers and .msg sources Debian's keys add; a Python package needs neither
        assert pkg in VENV_PROVIDED, '%s not installed and not provided by the venv' % pkg
        __import__(VENV_PROVIDED[pkg])


def test_pip_only_dependencies_are_listed_where_users_look():
    requirements = open(os.path.join(ROOT, 'requirements.txt')).read()
    # docs/ros-integration.md's "rosdep" is where a user installing into a workspace reads it
    docs = open(os.path.join(ROOT, 'docs', 'ros-integration.md')).read()
    for name in PIP_ONLY:
        assert re.search(r'^%s==' % re.escape(name), requirements, re.M), name
        assert name in docs, name


@pytest.mark.skipif(not shutil.which('catkin_lint'), reason='catkin-lint not installed')
def test_catkin_lint_finds_no_error(rosdep_env):
    out = subprocess.run(['catkin_lint', '-W0', '--pkg', 'sk_tracking', ROOT], capture_output=True, text=True,
                         timeout=120, env=rosdep_env)
    assert out.returncode == 0 and 'found 0 problems' in out.stdout + out.stderr, out.stdout + out.stderr
