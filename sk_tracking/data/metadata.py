"""The metadata file beside a dataset CSV (``NAME.json``, format 1): where it is, reading it
with its schema checked, and writing it atomically.

Fields: parts, per-class row counts, the sources the rows came from (``first_row`` is the
0-based index of a source's first data row, the header not counted, and ``n_rows`` its row
count, so the rows of one take can be grouped), the MediaPipe version and the
created/updated times (UTC, ISO 8601)."""

import datetime
import json
import os

from sk_tracking.core import files, paths
from sk_tracking.data.project import FORMAT_VERSION, DatasetError


def metadata_path(csv_path):
    """The metadata file beside a CSV file: same name, ``.json``."""
    root, _ = os.path.splitext(csv_path)
    return root + '.json'


def mediapipe_version():
    """The installed MediaPipe version (read from package metadata, without importing it)."""
    try:
        from importlib import metadata
        return metadata.version('mediapipe')
    except Exception:  # not installed, or metadata unreadable: recorded as unknown
        return 'unknown'


def utc_now_iso():
    """The current UTC time as ``YYYY-MM-DDTHH:MM:SSZ``."""
    return datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ')


def read_metadata(json_path):
    """The metadata dict of ``json_path``, or None if the file does not exist.

    Raises:
        DatasetError: when the file is not a regular file (a FIFO, a device), is larger
            than :data:`sk_tracking.core.files.MAX_METADATA_BYTES`, is not valid JSON, nests
            deeper than :data:`sk_tracking.core.files.MAX_JSON_DEPTH` or is not format 1.
    """
    if not os.path.exists(json_path):
        return None
    try:
        meta = files.loads_json(files.read_bytes(json_path, files.MAX_METADATA_BYTES))
    except OSError as exc:
        raise DatasetError('%s: unreadable metadata: %s' % (json_path, exc.strerror or exc)) from None
    except ValueError as exc:  # not UTF-8, not JSON, nested too deep
        raise DatasetError('%s: unreadable metadata: %s' % (json_path, exc)) from None
    if not isinstance(meta, dict) or meta.get('format') != FORMAT_VERSION:
        raise DatasetError('%s: metadata format %r, expected %d'
                           % (json_path, meta.get('format') if isinstance(meta, dict) else None,
                              FORMAT_VERSION))
    problem = _metadata_problem(meta)
    if problem:
        raise DatasetError('%s: metadata %s' % (json_path, problem))
    return meta


def _is_count(value):
    return isinstance(value, int) and not isinstance(value, bool) and value >= 0


def _metadata_problem(meta):
    """What is wrong with the shape of a format-1 metadata dict, or None."""
    parts = meta.get('parts')
    if parts is not None and not (isinstance(parts, list) and all(isinstance(p, str) for p in parts)):
        return 'parts must be a list of part names, got %r' % (parts,)
    classes = meta.get('classes')
    if classes is not None and not (isinstance(classes, dict) and all(_is_count(n) for n in classes.values())):
        return 'classes must map class names to row counts, got %r' % (classes,)
    sources = meta.get('sources')
    if sources is None:
        return None
    if not isinstance(sources, list):
        return 'sources must be a list, got %r' % (sources,)
    for source in sources:
        if not (isinstance(source, dict) and isinstance(source.get('name'), str)
                and _is_count(source.get('first_row')) and _is_count(source.get('n_rows'))):
            return 'source %r needs a name, first_row >= 0 and n_rows >= 0' % (source,)
    return None


def write_metadata(json_path, meta):
    """Writes ``meta`` atomically (temporary file, then rename), so a reader never sees half.

    Raises:
        OSError: when the file cannot be written (the temporary file is removed).
    """
    try:
        paths.atomic_write_text(json_path, json.dumps(meta, indent=1) + '\n')
    except paths.PathError as exc:
        raise OSError(getattr(exc.__cause__, 'errno', None), str(exc)) from exc
