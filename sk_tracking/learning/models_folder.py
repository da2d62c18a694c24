"""The models folder: where bundles live, which bundle a name or path means, and what it holds.

Bundles live in ``<data_dir>/models`` (:func:`models_dir`). :func:`resolve` turns a
bundle name or path into a checked path (inside the data directory unless asked
otherwise: a model file can run code when it loads), :func:`output_path` checks where a
new bundle may be written, and :func:`list_bundles` lists the folder's bundles without
loading any model. Saving and loading are :mod:`sk_tracking.learning.bundle`'s.

This module never imports rospy."""

import collections
import os
from typing import List, Optional

from sk_tracking.core import paths
from sk_tracking.data.project import expand_data_dir
from sk_tracking.learning.bundle_format import EXTENSION, MODELS_SUBDIR, BundleError, verify


def models_dir(data_dir: str) -> str:
    """Where bundles live: ``<data_dir>/models`` (``~`` and variables expanded)."""
    return os.path.join(expand_data_dir(data_dir), MODELS_SUBDIR)


def resolve(model: str, data_dir: str, allow_outside: bool = False) -> str:
    """The path of a bundle given by name or path, checked against the data directory.

    Args:
        model: a bundle name (``demo`` or ``demo.skbundle``, looked up in
            ``<data_dir>/models``), or a path (absolute, or relative to ``data_dir``).
        data_dir: the data directory.
        allow_outside: accept a path outside ``data_dir`` (an explicit user choice).

    Raises:
        BundleError: for an empty name, or a path outside ``data_dir`` without
            ``allow_outside``.
    """
    model = str(model or '').strip()
    if not model:
        raise BundleError('no model given')
    data_dir = expand_data_dir(data_dir)
    if os.sep not in model and not model.startswith('.'):
        name = model if model.endswith(EXTENSION) else model + EXTENSION
        path = os.path.join(models_dir(data_dir), name)
    else:
        path = os.path.join(data_dir, os.path.expanduser(model))
    real = os.path.realpath(path)
    root = os.path.realpath(data_dir)
    if not allow_outside and os.path.commonpath([real, root]) != root:
        raise BundleError('%s is outside the data directory %s; a model file can run code when '
                          'it loads, so only bundles under the data directory are read unless '
                          'explicitly allowed (allow_outside_data_dir / --allow-outside)' % (real, root))
    return real


def output_path(out: Optional[str], data_dir: str, allow_outside: bool = False) -> str:
    """The checked path to write a bundle to: ``out`` with ``.skbundle`` added when missing.

    Args:
        out: the bundle path (absolute, or relative to ``data_dir``).
        data_dir: the data directory (see :func:`sk_tracking.core.paths.writable_path`).
        allow_outside: accept a path outside ``data_dir``.

    Raises:
        sk_tracking.core.paths.PathError: for a folder (``DIR/``: it would become the hidden
            ``DIR/.skbundle``), a name that is hidden or only the extension (``models
            list`` never shows it), or any refusal of ``writable_path``.
    """
    text = str(out if out is not None else '')
    name = os.path.basename(text)
    if text.strip() and (text.endswith(os.sep) or name in ('', '.', '..')):
        raise paths.PathError('bundle path %s names a folder, not a file: give the bundle a name '
                              '(%sNAME%s)' % (text, text if text.endswith(os.sep) else text + os.sep, EXTENSION))
    if name.startswith('.'):
        raise paths.PathError('bundle path %s is a hidden file name (it starts with "."): "models list" would '
                              'never show it; give the bundle a plain name' % text)
    if not text.endswith(EXTENSION):
        text += EXTENSION
    return paths.writable_path(text, expand_data_dir(data_dir), allow_outside, what='bundle')


BundleEntry = collections.namedtuple('BundleEntry', ['path', 'meta', 'sha256', 'error', 'notes'])
BundleEntry.__doc__ = """One file of :func:`list_bundles`.

Attributes:
    path: the file.
    meta: its validated metadata, or None when ``error`` is set.
    sha256: the bundle checksum ('' on error).
    error: why it is not a usable bundle ('' when it is).
    notes: warnings (an old format).
"""


def list_bundles(data_dir: str) -> List[BundleEntry]:
    """The bundles in ``<data_dir>/models``, newest first, without loading any model.

    Sizes, checksums and the metadata schema are checked (no model is unpacked), so a
    listed entry says what the file holds.

    Returns:
        list of :class:`BundleEntry`.
    """
    folder = models_dir(expand_data_dir(data_dir))
    if not os.path.isdir(folder):
        return []
    out: List[BundleEntry] = []
    for name in os.listdir(folder):
        if not name.endswith(EXTENSION) or name.startswith('.'):
            continue
        path = os.path.join(folder, name)
        try:
            checked = verify(path)
            out.append(BundleEntry(path, checked.meta, checked.sha256, '', checked.notes))
        except BundleError as exc:
            out.append(BundleEntry(path, None, '', str(exc).replace(path + ': ', '', 1), []))
    out.sort(key=lambda e: ((e.meta or {}).get('created') or '', e.path), reverse=True)
    return out
