"""Where the package may write, and writing so that a file is either whole or absent.

Every file the package writes (dataset CSV and metadata, model bundles, training
reports, confusion-matrix PNGs, generated datasets) goes through
:func:`writable_path` first: the path is resolved against the data directory,
symlinks included, and refused when it lands outside it (unless the user explicitly
allowed that), names an existing folder, has a file name the file system cannot
hold, or sits under something that is not a folder. The checks run before any work,
so a bad path costs nothing and leaves nothing.

:func:`atomic_write` then writes a new file as a temporary file in the same folder,
renamed into place only when complete: a crash, a full disk or an exception leaves
either the old file or nothing, never half a file.

Every other file the package writes (the demo's summary and plots, the demo monitor's
snapshots, the benchmarks' plots) goes through :func:`atomic_write` and its helpers too;
the one exception is the CSV logger's append of each new row to its open dataset
(``data/dataset_writer.py``), which cannot be atomic and repairs a torn last line instead.

This module is plain Python; it never imports rospy.
"""

import contextlib
import json
import os
import tempfile
from typing import IO, Any, Iterator, Optional

from sk_tracking.core.errors import DataError

#: Longest file name (one path component, in bytes) assumed when the file system
#: cannot say; 255 is the limit of ext4, xfs, btrfs and tmpfs.
DEFAULT_NAME_MAX = 255


def _read_umask() -> int:
    # os.umask can only be read by setting it: done once, at import, before any node starts
    # threads (setting it later, in a threaded node, would race with every file being created).
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


#: The process's umask when this module was imported.
UMASK = _read_umask()

#: The mode a finished file gets (mkstemp makes it 0600): what ``open`` would give it.
FILE_MODE = 0o666 & ~UMASK


class PathError(DataError):
    """A path cannot be written. The message names the path and what it was for."""


class OutsideDataDirError(PathError):
    """A path resolves (after symlinks) outside the data directory."""


class WriteError(PathError):
    """A checked path could not be written (disk full, I/O error); nothing was left behind."""


def _name_max(folder: str) -> int:
    """The longest file name ``folder``'s file system accepts, in bytes."""
    try:
        return os.pathconf(folder, 'PC_NAME_MAX')
    except (OSError, ValueError):  # pathconf unsupported or folder missing
        return DEFAULT_NAME_MAX


def _existing_ancestor(path: str) -> str:
    """The nearest ancestor of ``path`` (or ``path`` itself) that exists."""
    current = path
    while not os.path.lexists(current):
        parent = os.path.dirname(current)
        if parent == current:
            break
        current = parent
    return current


def check_data_dir(data_dir: Any, what: str = 'data directory') -> str:
    """Returns the absolute, symlink-resolved data directory, checked to be usable.

    The folder need not exist yet (writers create it), but whatever part of it
    exists must be a folder.

    Args:
        data_dir: the data directory (``~`` and variables already expanded or not).
        what: how the path is named in an error message.

    Raises:
        PathError: when the path, or an existing part of it, is not a folder.
    """
    text = os.path.expandvars(os.path.expanduser(str(data_dir)))
    if not text.strip():
        raise PathError('the %s is empty' % what)
    if '\x00' in text:
        raise PathError('the %s %r contains a NUL character' % (what, text))
    root = os.path.realpath(text)
    ancestor = _existing_ancestor(root)
    if ancestor == root and not os.path.isdir(root):
        raise PathError('the %s %s is not a folder' % (what, root))
    if not os.path.isdir(ancestor):
        raise PathError('the %s %s cannot be created: %s is not a folder' % (what, root, ancestor))
    return root


def writable_path(path: Any, data_dir: Any, allow_outside: bool = False, what: str = 'file') -> str:
    """The resolved path to write ``path`` to, checked before anything is written.

    Args:
        path: absolute, or relative to ``data_dir``; ``~`` is expanded.
        data_dir: the data directory every write stays under.
        allow_outside: accept a path outside ``data_dir`` (an explicit user choice,
            ``--allow-outside`` / ``allow_outside_data_dir``).
        what: what the file is ("bundle", "report", "dataset"...), for the message.

    Returns:
        str: the absolute path with every symlink resolved, so a write follows no
        link the check did not see.

    Raises:
        OutsideDataDirError: when the resolved path is outside ``data_dir`` and
            ``allow_outside`` is false.
        PathError: for an empty path, a NUL character, an existing folder at the path,
            a file name longer than the file system allows, a parent that is not a
            folder, or a parent folder that exists but cannot be written.
    """
    root = check_data_dir(data_dir)
    text = str(path if path is not None else '')
    if not text.strip():
        raise PathError('no %s path given' % what)
    if '\x00' in text:
        raise PathError('%s path %r contains a NUL character' % (what, text))
    joined = os.path.join(root, os.path.expanduser(text))
    if joined.endswith(os.sep) or os.path.basename(joined) in ('', '.', '..'):
        raise PathError('%s path %s names a folder, not a file' % (what, joined))
    real = os.path.realpath(joined)
    if not allow_outside and os.path.commonpath([real, root]) != root:
        raise OutsideDataDirError(
            '%s path %s resolves to %s, outside the data directory %s; writing there needs an '
            'explicit --allow-outside (allow_outside_data_dir)' % (what, joined, real, root))
    if os.path.isdir(real):
        raise PathError('%s path %s is a folder, not a file' % (what, real))
    name = os.path.basename(real)
    limit = _name_max(_existing_ancestor(os.path.dirname(real)))
    if len(os.fsencode(name)) > limit:
        raise PathError('%s file name %s... is %d bytes long; the file system allows %d'
                        % (what, name[:40], len(os.fsencode(name)), limit))
    ancestor = _existing_ancestor(os.path.dirname(real))
    if not os.path.isdir(ancestor):
        raise PathError('%s path %s cannot be created: %s is not a folder' % (what, real, ancestor))
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise PathError('%s path %s cannot be written: no write permission in %s' % (what, real, ancestor))
    if os.path.exists(real) and not os.access(real, os.W_OK):
        raise PathError('%s path %s cannot be written: the file is read-only' % (what, real))
    return real


def make_parent(path: str) -> None:
    """Creates the folder ``path`` goes in (and its parents) if missing.

    Raises:
        WriteError: when the folder cannot be created (the message says why).
    """
    folder = os.path.dirname(path)
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise WriteError('cannot create folder %s: %s' % (folder, exc.strerror or exc)) from exc


@contextlib.contextmanager
def atomic_write(path: str, mode: str = 'w', encoding: str = 'utf-8',
                 newline: Optional[str] = None) -> Iterator[IO[Any]]:
    """Opens a temporary file beside ``path`` and renames it onto ``path`` when the block ends.

    If the block raises (or the rename fails) the temporary file is removed and an
    existing file at ``path`` is left as it was. ``path`` should come from
    :func:`writable_path`. The folder is created if missing.

    Args:
        path: the final file path.
        mode: ``'w'`` (text) or ``'wb'`` (bytes).
        encoding: text encoding (ignored for ``'wb'``).
        newline: passed to :func:`open` for text mode (``''`` for the csv module).

    Yields:
        the open temporary file.

    Raises:
        WriteError: when the file cannot be created or completed (disk full, I/O error);
            nothing is left behind.
    """
    if mode not in ('w', 'wb'):
        raise ValueError('atomic_write mode must be "w" or "wb", got %r' % (mode,))
    make_parent(path)
    folder, name = os.path.split(path)
    try:
        fd, tmp = tempfile.mkstemp(prefix='.%s.' % name[:100], suffix='.tmp', dir=folder)
    except OSError as exc:
        raise WriteError('cannot write %s: %s' % (path, exc.strerror or exc)) from exc
    try:
        opened: IO[Any] = os.fdopen(fd, mode) if 'b' in mode else \
            os.fdopen(fd, mode, encoding=encoding, newline=newline)
        with opened as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, FILE_MODE)  # mkstemp makes the file 0600
        os.replace(tmp, path)
    except OSError as exc:
        _remove_quietly(tmp)
        raise WriteError('cannot write %s: %s' % (path, exc.strerror or exc)) from exc
    except BaseException:
        _remove_quietly(tmp)
        raise


def atomic_write_bytes(path: str, data: bytes) -> None:
    """Writes ``data`` (bytes) to ``path`` whole or not at all (see :func:`atomic_write`)."""
    with atomic_write(path, 'wb') as handle:
        handle.write(data)


def atomic_write_text(path: str, text: str) -> None:
    """Writes ``text`` (UTF-8) to ``path`` whole or not at all (see :func:`atomic_write`)."""
    with atomic_write(path, 'w') as handle:
        handle.write(text)


def atomic_write_json(path: str, document: Any, **dump_kwargs: Any) -> None:
    """Writes ``document`` as JSON to ``path`` whole or not at all (``dump_kwargs`` as ``json.dumps``)."""
    atomic_write_text(path, json.dumps(document, **dump_kwargs))


def atomic_write_figure(path: str, figure: Any, **savefig_kwargs: Any) -> None:
    """Saves a matplotlib ``figure`` to ``path`` whole or not at all (format from the extension)."""
    with atomic_write(path, 'wb') as handle:
        figure.savefig(handle, format=os.path.splitext(path)[1][1:] or 'png', **savefig_kwargs)


def _remove_quietly(path: str) -> None:
    """Removes ``path``; a file that is already gone (or cannot go) is no further error."""
    with contextlib.suppress(OSError):
        os.unlink(path)
