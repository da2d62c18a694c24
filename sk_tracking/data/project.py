"""A project in the data directory: the data directory itself, the project's name and its
two files (``NAME.csv`` and ``NAME.json``), and the errors of datasets on disk."""

import os

from sk_tracking.core import paths



#: The metadata format this module writes.
FORMAT_VERSION = 1

#: Where user data goes when nothing else is said (expanded at run time).
DEFAULT_DATA_DIR = '~/.ros/sk_tracking'


class DatasetError(ValueError):
    """A dataset file cannot be used as asked. The message names the file."""


class HeaderMismatchError(DatasetError):
    """An existing project file has another layout than the rows to append."""


class WriteFailedError(DatasetError):
    """Rows could not be written (disk full, I/O error). The file keeps only whole rows."""


def expand_data_dir(data_dir):
    """``data_dir`` with ``~`` and environment variables expanded (at run time, not import)."""
    return os.path.abspath(os.path.expandvars(os.path.expanduser(str(data_dir or DEFAULT_DATA_DIR))))


def check_project_name(project):
    """Returns ``project`` if it can name a file in the data directory.

    Raises:
        DatasetError: for an empty name, a path separator, a leading dot, a control
            character, or a name too long for a file name (with ``.json`` added).
    """
    name = str(project).strip()
    if not name or '/' in name or '\\' in name or name.startswith('.'):
        raise DatasetError('project name %r must be a plain file name (no "/", no leading ".")' % (project,))
    if any(ord(ch) < 32 or ord(ch) == 127 for ch in name):
        raise DatasetError('project name %r has a control character' % (name,))
    n_bytes = len(os.fsencode(name + '.json'))
    if n_bytes > paths.DEFAULT_NAME_MAX:
        raise DatasetError('project name of %d characters is too long: with ".json" it takes %d bytes, '
                           'a file name holds at most %d' % (len(name), n_bytes, paths.DEFAULT_NAME_MAX))
    return name


def project_paths(data_dir, project, allow_outside=False):
    """The (csv_path, json_path) of ``project`` in ``data_dir`` (expanded), checked for writing.

    Both paths go through :func:`sk_tracking.core.paths.writable_path`: a symlink out of the
    data directory (unless ``allow_outside``), a folder in the file's place or a data
    directory that is a file is refused here, before anything is recorded. Both come
    back with symlinks resolved, each on its own: pass both to :class:`DatasetWriter`,
    since a symlinked ``<project>.csv`` has its metadata at ``<project>.json`` in the data
    directory (where readers of ``<data_dir>/<project>.csv`` look), not beside the link's
    target.

    Args:
        data_dir: the data directory (``~`` and variables are expanded).
        project: the project name (a plain file name, see :func:`check_project_name`).
        allow_outside: accept project files that resolve outside ``data_dir`` (the
            user's explicit ``--allow-outside`` / ``allow_outside_data_dir``).

    Raises:
        DatasetError: for a bad project name or a path that cannot be written.
    """
    name = check_project_name(project)
    root = expand_data_dir(data_dir)
    try:
        return tuple(paths.writable_path(name + ext, root, allow_outside, what='project file')
                     for ext in ('.csv', '.json'))
    except paths.PathError as exc:
        raise DatasetError(str(exc)) from None
