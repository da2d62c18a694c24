"""Only regular files are opened, files read whole are bounded, JSON and YAML nesting too.

Every "no hang" check runs the reader in a child process with a generous timeout and a
memory limit: without its guard a FIFO blocks the open for good (SIGINT does not end
it) and ``/dev/zero`` is read until the memory runs out, which must fail the test, not
the machine. The child prints the one line the caller would show (or its exit status
for the CLI) and the test checks it names the file and says why.
"""

import os
import resource
import subprocess
import sys
import textwrap

import pytest

from sk_tracking.core import files

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: Far longer than any of these takes with its guard (a second or two, Python start-up).
TIMEOUT_S = 60
#: The child's address space: enough for numpy, OpenCV and scikit-learn, not for /dev/zero.
MEMORY_BYTES = 6 << 30


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_BYTES, MEMORY_BYTES))


def run_child(args, cwd=None):
    """(exit status, stdout, stderr) of a child Python; fails the test when it hangs."""
    env = dict(os.environ, PYTHONPATH=ROOT + os.pathsep + os.environ.get('PYTHONPATH', ''))
    try:
        out = subprocess.run([sys.executable] + list(args), capture_output=True, text=True, timeout=TIMEOUT_S,
                             cwd=cwd or ROOT, env=env, preexec_fn=_limit_memory)
    except subprocess.TimeoutExpired:
        pytest.fail('%s did not end within %d s (blocked on a FIFO or reading a device?)'
                    % (' '.join(args), TIMEOUT_S))
    return out.returncode, out.stdout, out.stderr


def run_code(code):
    """Runs ``code`` in a child; it prints its result. Returns stdout, stripped."""
    status, out, err = run_child(['-c', textwrap.dedent(code)])
    assert status == 0, err
    return out.strip()


def cli(*argv):
    return run_child(['-m', 'sk_tracking'] + [str(a) for a in argv])


@pytest.fixture
def hostile(tmp_path):
    """A FIFO and a symlink to /dev/zero, by name (ext appended), in ``folder``."""
    def make(folder, name, kind):
        os.makedirs(str(folder), exist_ok=True)
        path = os.path.join(str(folder), name)
        if kind == 'fifo':
            os.mkfifo(path)
        else:
            os.symlink('/dev/zero', path)
        return path
    return make


def one_line(err):
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and 'Traceback' not in err, err
    return lines[0]


# --- the library function ------------------------------------------------------------

@pytest.mark.parametrize('kind, says', [('fifo', 'a FIFO'), ('zero', 'a character device')])
def test_open_regular_refuses_a_fifo_or_a_device_by_name(tmp_path, hostile, kind, says):
    path = hostile(tmp_path, 'x.yaml', kind)
    out = run_code('''
        from sk_tracking.core import files
        try:
            files.read_bytes(%r, 1 << 20)
        except OSError as exc:
            print(type(exc).__name__, exc.filename, exc.strerror)
    ''' % path)
    assert out.startswith('NotRegularFileError %s is %s' % (path, says)), out


def test_a_fifo_or_a_device_is_refused_before_it_is_opened(tmp_path, monkeypatch):
    # Opening a device can act on it (a tape rewinds, a serial line hangs up): the stat
    # of the resolved path decides first.
    fifo = str(tmp_path / 'x.csv')
    os.mkfifo(fifo)
    link = str(tmp_path / 'zero.csv')
    os.symlink('/dev/zero', link)
    opened = []
    monkeypatch.setattr(os, 'open', lambda path, *a, **k: opened.append(path) or pytest.fail('opened %s' % path))
    for path in (fifo, link):
        with pytest.raises(files.NotRegularFileError):
            files.open_regular(path)
    assert opened == []


def test_a_file_swapped_for_a_fifo_after_the_check_is_refused_not_waited_on(tmp_path):
    # os.stat says "regular file", as it would have a moment before the swap: the open
    # must not block (O_NONBLOCK) and the descriptor's fstat must refuse it.
    fifo = str(tmp_path / 'swapped.json')
    os.mkfifo(fifo)
    out = run_code('''
        import os, stat
        from sk_tracking.core import files
        real_stat = os.stat
        class Regular:
            st_mode = stat.S_IFREG | 0o644
            st_size = 10
        os.stat = lambda path, *a, **k: Regular() if path == %r else real_stat(path, *a, **k)
        try:
            files.read_bytes(%r, 1 << 20)
        except files.NotRegularFileError as exc:
            print('refused:', exc.strerror)
    ''' % (fifo, fifo))
    assert out.startswith('refused: is a FIFO'), out


def test_read_bytes_refuses_a_file_over_its_bound_before_reading_it(tmp_path):
    path = tmp_path / 'big.yaml'
    path.write_bytes(b'a' * 101)
    with pytest.raises(files.FileTooLargeError, match='101 bytes, more than the 100 allowed'):
        files.read_bytes(str(path), 100)
    assert files.read_bytes(str(path), 101) == b'a' * 101


def test_json_nesting_is_bounded_without_recursion(tmp_path):
    deep = '[' * 200000 + ']' * 200000
    with pytest.raises(files.JSONDepthError, match='nest 200000 deep, more than the 64 allowed'):
        files.loads_json(deep)
    assert files.loads_json('{"a": [1, {"b": "[[[[{{"}]}') == {'a': [1, {'b': '[[[[{{'}]}
    assert files.json_depth(r'["\"[[[", [[]]]') == 3


# --- configs ---------------------------------------------------------------------------

CONFIG_READERS = {
    'robot_config': ('from sk_tracking.control.robot_config import load_robot_config as load, '
                     'RobotConfigError as Error'),
    'arm poses': 'from sk_tracking.rules.arm_poses import load_arm_config as load, ArmConfigError as Error',
    'action map': ('from sk_tracking.core.actions import ActionMap, ActionMapError as Error; '
                   'load = ActionMap.from_yaml'),
    'drone commands': ('from sk_tracking.control.drone_commands import DroneConfigError as Error, DroneConfig; '
                       'load = DroneConfig.from_yaml'),
    'performance': 'from sk_tracking.perception.performance import load_performance as load, '
                   'PerformanceError as Error',
}


@pytest.mark.parametrize('reader', sorted(CONFIG_READERS))
@pytest.mark.parametrize('kind', ['fifo', 'zero'])
def test_a_config_that_is_a_fifo_or_dev_zero_is_one_error_not_a_hang(tmp_path, hostile, reader, kind):
    path = hostile(tmp_path, 'config.yaml', kind)
    out = run_code('''
        %s
        try:
            load(%r)
        except Error as exc:
            print(exc)
    ''' % (CONFIG_READERS[reader], path))
    assert path in out and 'not a regular file' in out, out


def test_yaml_nested_100000_deep_is_one_error(tmp_path):
    from sk_tracking.rules.arm_poses import ArmConfigError, load_arm_config
    path = tmp_path / 'arm.yaml'
    path.write_text('poses: ' + '[' * 100000 + ']' * 100000 + '\n')
    with pytest.raises(ArmConfigError, match='nested more than 64 deep'):
        load_arm_config(str(path))


def test_a_config_over_its_size_bound_is_refused(tmp_path):
    from sk_tracking.rules.arm_poses import ArmConfigError, load_arm_config
    path = tmp_path / 'arm.yaml'
    path.write_text('# padding\n' * (files.MAX_CONFIG_BYTES // 10 + 1))
    with pytest.raises(ArmConfigError, match='more than the %d allowed' % files.MAX_CONFIG_BYTES):
        load_arm_config(str(path))


# --- models ----------------------------------------------------------------------------

@pytest.mark.system
@pytest.mark.parametrize('kind, says', [('fifo', 'a FIFO'), ('zero', 'a character device')])
def test_models_list_and_predict_refuse_a_fifo_or_dev_zero_bundle(tmp_path, hostile, kind, says):
    hostile(tmp_path / 'models', 'bad.skbundle', kind)
    status, out, err = cli('models', 'list', '--data-dir', tmp_path)
    assert status == 0 and 'bad' in out and says in out, out + err
    (tmp_path / 'rows.csv').write_text('class,x1\n')
    # --allow-outside: the symlink to /dev/zero leaves the data directory, which is refused
    # first otherwise; the FIFO's refusal must not depend on it.
    status, out, err = cli('predict', '--model', 'bad', '--data-dir', tmp_path, '--csv', tmp_path / 'rows.csv',
                           '--allow-outside')
    named = 'bad.skbundle' if kind == 'fifo' else '/dev/zero'  # the path resolved, as load names it
    assert status == 2 and named in one_line(err) and says in err, err


# --- datasets --------------------------------------------------------------------------

@pytest.mark.system
@pytest.mark.parametrize('kind', ['fifo', 'zero'])
def test_metadata_that_is_a_fifo_or_dev_zero_is_one_line(tmp_path, hostile, kind):
    import synthetic
    csv = synthetic.write_project(str(tmp_path), name='proj')
    os.unlink(str(tmp_path / 'proj.json'))
    hostile(tmp_path, 'proj.json', kind)
    status, out, err = cli('dataset', 'info', csv)
    assert status == 2 and 'proj.json' in one_line(err) and 'not a regular file' in err, out + err


# --- media -----------------------------------------------------------------------------

@pytest.mark.system
@pytest.mark.parametrize('kind', ['fifo', 'zero'])
def test_an_image_folder_holding_a_fifo_or_dev_zero_is_refused_by_name(tmp_path, hostile, kind):
    import cv2
    import numpy as np
    folder = tmp_path / 'images'
    folder.mkdir()
    cv2.imwrite(str(folder / 'a.png'), np.zeros((8, 8, 3), np.uint8))
    hostile(folder, 'b.png', kind)
    status, out, err = cli('landmarks', folder)
    assert status == 2 and 'b.png' in one_line(err) and 'not a regular file' in err, out + err


@pytest.mark.parametrize('kind', ['fifo', 'zero'])
def test_a_video_that_is_a_fifo_or_dev_zero_is_refused_by_name(tmp_path, hostile, kind):
    path = hostile(tmp_path, 'clip.mp4', kind)
    out = run_code('''
        from sk_tracking.perception.source_registry import open_source
        from sk_tracking.perception.sources import SourceError
        try:
            open_source(%r)
        except SourceError as exc:
            print(exc)
    ''' % path)
    assert path in out and 'not a regular file' in out, out


def test_the_checked_video_is_the_one_opencv_reads(tmp_path):
    import cv2
    import numpy as np
    from sk_tracking.perception.source_registry import open_source
    path = str(tmp_path / 'clip.avi')
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*'MJPG'), 10, (32, 24))
    for i in range(5):
        writer.write(np.full((24, 32, 3), i * 40, np.uint8))
    writer.release()
    with open_source(path) as source:
        assert len(list(source)) == 5 and source.frame_size == (32, 24)


@pytest.mark.parametrize('kind', ['fifo', 'zero'])
def test_a_bag_that_is_a_fifo_or_dev_zero_is_refused_by_name(tmp_path, hostile, kind):
    path = hostile(tmp_path, 'take.bag', kind)
    out = run_code('''
        from sk_tracking.commands import CommandError
        from sk_tracking.commands.bags import read_bag
        try:
            list(read_bag(%r))
        except CommandError as exc:
            print(exc)
    ''' % path)
    assert path in out and 'not a regular file' in out, out


def test_a_path_with_a_nul_byte_is_an_os_error_not_a_value_error():
    # os.stat raises ValueError for it, which no caller of a file read catches (a traceback).
    from sk_tracking.core.files import open_regular
    with pytest.raises(OSError, match='NUL byte'):
        open_regular('config\0.yaml')
