"""Every file the package writes goes through sk_tracking.core.paths (#25 item 3)."""

import ast
import glob
import os
import stat

import pytest

from sk_tracking.core import paths

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: Writes that may bypass core.paths, each with its reason: (file, function, call).
ALLOWED = {
    # The CSV logger appends each row to its open dataset: an append cannot be atomic; the
    # reader repairs a torn last line instead (data/dataset.py).
    ('sk_tracking/data/dataset_writer.py', 'open'),
    # The confusion-matrix PNG is made in memory (a BytesIO) and written last, atomically.
    ('sk_tracking/learning/trainer.py', 'savefig'),
}


def python_files():
    files = glob.glob(os.path.join(ROOT, 'sk_tracking', '**', '*.py'), recursive=True)
    files += [f for f in glob.glob(os.path.join(ROOT, 'scripts', '*')) if open(f, errors='replace').readline()
              .startswith('#!') and 'python' in open(f, errors='replace').readline()]
    return sorted(os.path.relpath(f, ROOT) for f in files)


def write_calls(source):
    """(call name, line) of each call that writes a file without core.paths."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Call):
            continue
        name = node.func.attr if isinstance(node.func, ast.Attribute) else getattr(node.func, 'id', '')
        owner = getattr(node.func.value, 'id', '') if isinstance(node.func, ast.Attribute) else ''
        if name == 'open' and owner == 'os':
            flags = {n.attr for n in ast.walk(node) if isinstance(n, ast.Attribute)}
            if flags & {'O_WRONLY', 'O_RDWR', 'O_CREAT', 'O_APPEND', 'O_TRUNC'}:
                found.append(('open', node.lineno))
        elif name == 'open':
            mode = node.args[1] if len(node.args) > 1 else next(
                (k.value for k in node.keywords if k.arg == 'mode'), None)
            if isinstance(mode, ast.Constant) and isinstance(mode.value, str) and set(mode.value) & set('wax+'):
                found.append(('open', node.lineno))
            elif mode is not None and not isinstance(mode, ast.Constant):
                found.append(('open', node.lineno))  # a mode we cannot read is a write until shown otherwise
        elif name in ('imwrite', 'savefig', 'umask', 'to_csv', 'dump', 'save', 'makedirs', 'mkdir'):
            if name == 'dump' and not (isinstance(node.func, ast.Attribute)
                                       and getattr(node.func.value, 'id', '') in ('json', 'yaml', 'pickle')):
                continue
            if name == 'save' and not (isinstance(node.func, ast.Attribute)
                                       and getattr(node.func.value, 'id', '') in ('np', 'numpy')):
                continue
            if name == 'to_csv' and node.args and not isinstance(node.args[0], ast.Constant):
                # to a handle (dataset_writer writes the frame into an atomic_write handle)
                continue
            found.append((name, node.lineno))
    return found


def test_no_module_or_node_writes_a_file_outside_core_paths():
    offenders = []
    for rel in python_files():
        if rel == 'sk_tracking/core/paths.py':
            continue
        with open(os.path.join(ROOT, rel)) as f:
            calls = write_calls(f.read())
        offenders += ['%s:%d %s' % (rel, line, name) for name, line in calls if (rel, name) not in ALLOWED]
    assert not offenders, 'write through sk_tracking.core.paths instead: %s' % ', '.join(offenders)


def test_the_scan_sees_each_kind_of_write():
    # The check above can only fail if the scan recognises these.
    source = ("open(p, 'w')\nopen(p, mode='ab')\nopen(p, m)\ncv2.imwrite(p, x)\nfig.savefig(p)\n"
              "os.umask(0)\njson.dump(d, f)\nnp.save(p, a)\nos.makedirs(d)\nos.open(p, os.O_WRONLY | os.O_CREAT)\n"
              "open(p)\nopen(p, 'rb')\nos.open(p, os.O_RDONLY)\n")
    assert [name for name, _ in write_calls(source)] == [
        'open', 'open', 'open', 'imwrite', 'savefig', 'umask', 'dump', 'save', 'makedirs', 'open']


def test_atomic_write_never_touches_the_process_umask(tmp_path, monkeypatch):
    # os.umask is process-wide: setting it in one thread while another creates a file gives
    # that file the wrong mode. The umask is read once, at import.
    def refuse(*_):
        raise AssertionError('os.umask called while writing')
    monkeypatch.setattr(os, 'umask', refuse)
    path = str(tmp_path / 'out.txt')
    paths.atomic_write_text(path, 'x')
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o666 & ~paths.UMASK


def test_the_umask_read_at_import_is_the_process_umask():
    current = os.umask(0o077)
    os.umask(current)
    assert paths.UMASK == current


def test_figures_and_json_are_written_whole(tmp_path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig = plt.figure()
    png = str(tmp_path / 'a' / 'plot.png')
    paths.atomic_write_figure(png, fig)
    plt.close(fig)
    with open(png, 'rb') as f:
        assert f.read(8) == b'\x89PNG\r\n\x1a\n'
    doc = str(tmp_path / 'doc.json')
    paths.atomic_write_json(doc, {'a': [1, 2]}, indent=1)
    with open(doc) as f:
        assert f.read() == '{\n "a": [\n  1,\n  2\n ]\n}'
    assert sorted(os.listdir(str(tmp_path))) == ['a', 'doc.json']  # no temporary file left


def test_a_failed_figure_leaves_nothing(tmp_path):
    class Broken:
        def savefig(self, handle, **_):
            handle.write(b'half')
            raise RuntimeError('renderer failed')
    with pytest.raises(RuntimeError):
        paths.atomic_write_figure(str(tmp_path / 'plot.png'), Broken())
    assert os.listdir(str(tmp_path)) == []
