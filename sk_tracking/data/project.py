"""A project in the data directory: the data directory itself, the project's name, its
two files (``NAME.csv`` and ``NAME.json``) and its session bag's prefix (:func:`bag_prefix`),
the errors of datasets on disk, and :func:`check_outputs`, the one check that no output
replaces an input, a project's file or another model."""

import os

from sk_tracking.core import files, paths
from sk_tracking.core.errors import DataError

#: The metadata format this module writes.
FORMAT_VERSION = 1

#: How every model bundle's file name ends (``sk_tracking.learning.bundle_format.EXTENSION``
#: is this one): declared below the learning layer so that :func:`check_outputs` knows a
#: bundle when an output would land on one.
BUNDLE_EXTENSION = '.skbundle'

#: Largest JSON file :func:`check_outputs` reads to tell a project's metadata from a
#: report (metadata of a few thousand sources fits in far less).
_MAX_METADATA_PEEK_BYTES = 4 << 20

#: Where user data goes when nothing else is said (expanded at run time).
DEFAULT_DATA_DIR = '~/.ros/sk_tracking'


class DatasetError(DataError):
    """A dataset file cannot be used as asked. The message names the file."""


class HeaderMismatchError(DatasetError):
    """An existing project file has another layout than the rows to append."""


class OutputConflictError(DatasetError, paths.PathError):
    """An output path is an input, a project's dataset or metadata, another model bundle
    or another output of the same run. Raised before any work; nothing is written."""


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


#: What ``rosbag record -o PREFIX`` adds to the prefix: ``_YYYY-MM-DD-HH-MM-SS.bag``
#: (and ``.active`` while recording); the checked name has the same length.
BAG_SUFFIX_EXAMPLE = '_2000-01-01-00-00-00.bag.active'


def bag_prefix(data_dir: str, project: str, allow_outside: bool = False) -> str:
    """The checked ``rosbag record -o`` prefix of a session's bag: ``<data_dir>/<project>``.

    The bag is user data like the CSV, so its name goes through the same checks before
    the recorder starts: a plain project name (no ``/``: ``../x`` would put the bag
    beside the data directory), a data directory that is (or can become) a folder, a
    bag name the file system can hold, write permission.

    Args:
        data_dir: the data directory (``~`` and variables are expanded).
        project: the project name.
        allow_outside: passed to :func:`sk_tracking.core.paths.writable_path`.

    Returns:
        str: the prefix, in the symlink-resolved data directory.

    Raises:
        DatasetError: naming the project or the path.
    """
    name = check_project_name(project)
    try:
        path = paths.writable_path(name + BAG_SUFFIX_EXAMPLE, expand_data_dir(data_dir), allow_outside,
                                   what='bag')
    except paths.PathError as exc:
        raise DatasetError(str(exc)) from None
    return os.path.join(os.path.dirname(path), name)


def _same_file(a, b):
    """True when ``a`` and ``b`` (resolved paths) are one file: one path, or hard links."""
    if a == b:
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist (yet)
        return False


def _looks_like_metadata(path):
    """True when the existing JSON file ``path`` is a dataset's metadata (format 1 with classes or parts)."""
    try:
        if os.path.getsize(path) > _MAX_METADATA_PEEK_BYTES:
            return True  # no report is this big; leave it alone rather than read it
        # a regular file only (a FIFO would block here), nesting bounded
        doc = files.loads_json(files.read_bytes(path, _MAX_METADATA_PEEK_BYTES).decode('utf-8', 'replace'))
    except (OSError, ValueError):
        return False
    return isinstance(doc, dict) and doc.get('format') == FORMAT_VERSION and ('classes' in doc or 'parts' in doc)


def _looks_like_dataset(path):
    """True when the existing file ``path`` starts with a dataset header (``class,``)."""
    try:
        with files.open_regular(path) as f:  # a FIFO would block here
            head = f.read(16)
    except OSError:
        return False
    return head.startswith(b'class,') or head.startswith(b'\xef\xbb\xbfclass,')


def project_file(path, data_dir):
    """What dataset file ``path`` (resolved) is, or None.

    A project's file is ``NAME.csv`` (the rows) or ``NAME.json`` (its metadata): at the top
    of the data directory, where projects live, whenever either of the two exists; in a
    folder below it (a dataset given to ``train --csv sub/x.csv``), when the CSV holds a
    dataset header or the JSON is format-1 metadata.

    Returns:
        a description such as ``"the dataset of project demo"``, or None.
    """
    root = os.path.realpath(expand_data_dir(data_dir))
    stem, ext = os.path.splitext(path)
    if ext not in ('.csv', '.json') or os.path.commonpath([path, root]) != root:
        return None
    name = os.path.basename(stem)
    csv_path, json_path = stem + '.csv', stem + '.json'
    top = os.path.dirname(path) == root
    is_project = ((os.path.isfile(csv_path) and (top or _looks_like_dataset(csv_path)))
                  or (os.path.isfile(json_path) and _looks_like_metadata(json_path)))
    if not is_project:
        return None
    where = 'project %s' % name if top else 'the dataset %s' % csv_path
    return ('the dataset of %s' if ext == '.csv' else 'the metadata of %s') % where


def check_outputs(outputs, data_dir, inputs=(), own=(), replace_hint=''):
    """Refuses, before any work, an output that would replace what it must not.

    Every command and node that writes calls this with all its outputs and inputs once
    their paths are checked (:func:`sk_tracking.core.paths.writable_path`,
    :func:`project_paths`). An output may not be

    - another output of the same run, or one of the run's inputs (a dataset's metadata
      beside it counts as an input too), hard links included;
    - a dataset or metadata file of any project in the data directory (see
      :func:`project_file`), unless it is in ``own``: the writer's own project, which
      ``record`` and the logger append to;
    - an existing model bundle (``*.skbundle``), unless it is in ``own``: the bundle a
      training run may replace (the same dataset's, or any with ``--replace``).

    Args:
        outputs: ``(what, path)`` pairs ("bundle", "report JSON"...; paths resolved);
            a false path is skipped (an output not asked for).
        data_dir: the data directory.
        inputs: paths the run reads.
        own: output paths the run may replace.
        replace_hint: how to allow replacing a bundle (``--replace``, ``replace:=true``),
            added to the message of a ``bundle`` output that lands on another model.

    Raises:
        OutputConflictError: one line naming the output, the path and what it would replace.
    """
    outputs = [(what, os.path.realpath(path)) for what, path in outputs if path]
    read = []
    for path in inputs:
        if path:
            path = os.path.realpath(os.path.expanduser(str(path)))
            read.append(path)
            if path.endswith('.csv'):
                read.append(path[:-len('.csv')] + '.json')
    own = {os.path.realpath(p) for p in own if p}
    for i, (what, path) in enumerate(outputs):
        for other_what, other in outputs[:i]:
            if _same_file(path, other):
                raise OutputConflictError('the %s and the %s are the same file %s: give each output its own path'
                                          % (other_what, what, path))
        for source in read:
            if _same_file(path, source):
                raise OutputConflictError('%s path %s is an input of this run%s: an output never replaces '
                                          'an input; choose another path'
                                          % (what, path, '' if source == path else ' (%s)' % source))
        if path in own:
            continue
        described = project_file(path, data_dir)
        if described:
            raise OutputConflictError('%s path %s is %s: an output never replaces a project\'s file; choose '
                                      'another path' % (what, path, described))
        if path.endswith(BUNDLE_EXTENSION) and os.path.isfile(path):
            if what == 'bundle':
                raise OutputConflictError('bundle path %s is the bundle of another model: %schoose another path'
                                          % (path, 'give %s to replace it, or ' % replace_hint if replace_hint else ''))
            raise OutputConflictError('%s path %s is a model bundle: an output never replaces a model; choose '
                                      'another path' % (what, path))
