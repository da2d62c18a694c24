"""The bundle file, without its model: members, size limits, checksums and the metadata schema.

:func:`verify` reads a ``.skbundle`` zip's members (each bounded in size before it is read),
checks ``SHA256SUMS`` (format 2) or the model checksum in ``meta.json`` (format 1) and
validates the metadata against its schema; :mod:`sk_tracking.learning.bundle` then loads the
model. Every refusal is a :class:`BundleError` with one line saying why."""

import collections
import hashlib
import math
import re
import zipfile
import zlib

from sk_tracking.core import files
from sk_tracking.core.config_files import brief
from sk_tracking.core.errors import ModelError
from sk_tracking.data.project import BUNDLE_EXTENSION
from sk_tracking.perception.layout import Layout, LayoutError



FORMAT = 2
#: Formats this version reads (1: checksum over the model only).
READABLE_FORMATS = (1, 2)
EXTENSION = BUNDLE_EXTENSION
MODELS_SUBDIR = 'models'
MODEL_MEMBER = 'model.skops'
META_MEMBER = 'meta.json'
SUMS_MEMBER = 'SHA256SUMS'

#: Longest ``metrics.selection_reason`` accepted (the trainer's lines are under 200).
MAX_REASON_CHARS = 500

#: Largest ``meta.json`` read (classes, metrics and a few confusion matrices fit in far less).
MAX_META_BYTES = 1 << 20
#: Largest ``model.skops`` read, and largest total of the arrays inside it; a random
#: forest on the full holistic layout is a few MB.
MAX_MODEL_BYTES = 256 << 20
_MAX_SUMS_BYTES = 4096
MEMBER_LIMITS = {META_MEMBER: MAX_META_BYTES, MODEL_MEMBER: MAX_MODEL_BYTES, SUMS_MEMBER: _MAX_SUMS_BYTES}
#: Largest bundle file opened: its members at their limits, stored, with the zip's own records.
MAX_BUNDLE_BYTES = sum(MEMBER_LIMITS.values()) + (1 << 20)


_HEX64 = re.compile(r'^[0-9a-f]{64}$')

#: The note a format-1 bundle loads with.
LEGACY_NOTE = ('bundle format 1: its metadata is not covered by the checksum; retrain it '
               '(python -m sk_tracking train, or train-motion) for a fully checked bundle')


class BundleError(ModelError):
    """A bundle cannot be written, found, trusted or used. The message says why."""


def sums_text(members):
    """``SHA256SUMS`` of ``members`` (name -> bytes), in ``sha256sum`` format, sorted by name."""
    return ''.join('%s  %s\n' % (hashlib.sha256(data).hexdigest(), name)
                   for name, data in sorted(members.items())).encode('ascii')


Verified = collections.namedtuple('Verified', ['meta', 'sha256', 'format', 'model_bytes', 'notes'])
Verified.__doc__ = """A bundle file whose sizes, checksums and metadata schema passed.

Attributes:
    meta: the validated ``meta.json`` document (a dict).
    sha256: the bundle checksum (see :attr:`Bundle.sha256`).
    format: 1 or 2.
    model_bytes: the ``model.skops`` member, not yet unpacked.
    notes: warnings to show the user (an old format).
"""


def _read_members(path):
    """name -> bytes of a bundle's members, each bounded before it is read.

    Raises:
        BundleError: on a missing or non-zip file, an unexpected, repeated or missing
            member, or a member larger than its limit.
    """
    try:
        # A FIFO or a device named like a bundle is refused by name, never opened.
        with files.open_regular(path, MAX_BUNDLE_BYTES) as f, zipfile.ZipFile(f) as z:
            infos = z.infolist()
            names = [i.filename for i in infos]
            if len(set(names)) != len(names):
                raise BundleError('%s: not a model bundle (a member appears twice)' % path)
            unknown = sorted(n for n in names if n not in MEMBER_LIMITS)
            if unknown:
                raise BundleError('%s: not a model bundle (unexpected member %s)' % (path, ', '.join(unknown)[:200]))
            for needed in (META_MEMBER, MODEL_MEMBER):
                if needed not in names:
                    raise BundleError('%s: not a model bundle (no %s)' % (path, needed))
            members = {}
            for info in infos:
                limit = MEMBER_LIMITS[info.filename]
                if info.file_size > limit:
                    raise BundleError('%s: %s declares %d bytes, more than the %d a bundle member may hold; '
                                      'refusing to read it' % (path, info.filename, info.file_size, limit))
                # zipfile never returns more than the declared size (a member that
                # inflates further fails its CRC check), so the check above bounds the read.
                members[info.filename] = z.read(info)
            return members
    except BundleError:
        raise
    except FileNotFoundError:
        raise BundleError('%s: no such bundle' % path) from None
    except IsADirectoryError:
        raise BundleError('%s: a folder, not a bundle file' % path) from None
    except (files.NotRegularFileError, files.FileTooLargeError) as exc:
        raise BundleError('%s: %s' % (path, exc.strerror)) from None
    except (OSError, EOFError, ValueError, NotImplementedError, RuntimeError, zlib.error, zipfile.BadZipFile,
            zipfile.LargeZipFile) as exc:
        # zipfile raises all of these on damaged archives (truncated, bad CRC, corrupt
        # deflate stream, unknown compression method, encrypted member).
        raise BundleError('%s: not a model bundle (%s)' % (path, short_error(exc))) from None


def short_error(exc):
    text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return text[:200]


def _parse_json(data, path):
    try:
        return files.loads_json(data.decode('utf-8'))
    except (UnicodeDecodeError, ValueError) as exc:  # JSONDepthError too: never a RecursionError
        raise BundleError('%s: %s is not valid JSON (%s)' % (path, META_MEMBER, short_error(exc))) from None


def _check_sums(members, path):
    """The bundle checksum after checking ``SHA256SUMS`` against the members' bytes."""
    try:
        text = members[SUMS_MEMBER].decode('ascii')
    except UnicodeDecodeError:
        raise BundleError('%s: %s is damaged (not text)' % (path, SUMS_MEMBER)) from None
    listed = {}
    for line in text.splitlines():
        digest, sep, name = line.partition('  ')
        if not sep or not _HEX64.match(digest) or name in listed:
            raise BundleError('%s: %s is damaged (line %r)' % (path, SUMS_MEMBER, line[:80]))
        listed[name] = digest
    if sorted(listed) != sorted((META_MEMBER, MODEL_MEMBER)):
        raise BundleError('%s: %s must list %s and %s, it lists %s'
                          % (path, SUMS_MEMBER, META_MEMBER, MODEL_MEMBER, ', '.join(sorted(listed))[:200]))
    for name, wanted in sorted(listed.items()):
        got = hashlib.sha256(members[name]).hexdigest()
        if got != wanted:
            raise BundleError('%s: %s checksum %s does not match its metadata checksums (%s in %s); the '
                              'file was changed or damaged, refusing to load it'
                              % (path, name, got[:16], wanted[:16], SUMS_MEMBER))
    return hashlib.sha256(members[SUMS_MEMBER]).hexdigest()


def verify(path):
    """Reads a bundle file's members and checks sizes, checksums and metadata; loads no model.

    Returns:
        a :class:`Verified`.

    Raises:
        BundleError: with one line naming the problem.
    """
    members = _read_members(path)
    notes = []
    if SUMS_MEMBER in members:
        # Checksums over the raw bytes first: an edited meta.json is "changed", not "bad".
        digest = _check_sums(members, path)
        meta = validate_meta(_parse_json(members[META_MEMBER], path), path)
        if meta['format'] != FORMAT:
            raise BundleError('%s: has %s but says format %r; only format %d bundles have one'
                              % (path, SUMS_MEMBER, meta['format'], FORMAT))
    else:
        meta = validate_meta(_parse_json(members[META_MEMBER], path), path)
        if meta['format'] != 1:
            raise BundleError('%s: format %d bundle without %s: the file is damaged' % (path, meta['format'],
                                                                                        SUMS_MEMBER))
        digest = hashlib.sha256(members[MODEL_MEMBER]).hexdigest()
        if digest != meta['sha256']:
            raise BundleError('%s: model checksum %s does not match its metadata (%s); the file was changed '
                              'or damaged, refusing to load it' % (path, digest[:16], meta['sha256'][:16]))
        notes.append(LEGACY_NOTE)
    return Verified(meta, digest, meta['format'], members[MODEL_MEMBER], notes)


def read_meta(path):
    """The validated metadata of a bundle file (checksums checked), without loading its model.

    Raises:
        BundleError: when the file is missing, not a bundle, damaged or its metadata bad.
    """
    return verify(path).meta


# --- the metadata schema ---------------------------------------------------------------

def _fail(path, field, problem):
    raise BundleError('%s: bad metadata: %s %s' % (path, field, problem))


def _is_int(value):
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _string_list(meta, field, path, allow_empty=False):
    value = meta.get(field)
    if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
        _fail(path, field, 'must be a list of non-empty strings, got %s' % brief(value))
    if not value and not allow_empty:
        _fail(path, field, 'must not be empty')
    if len(set(value)) != len(value):
        _fail(path, field, 'lists a name twice')
    return value


def validate_meta(meta, path=''):
    """Checks a ``meta.json`` document against the bundle schema.

    Schema: ``format`` (1 or 2), ``classes`` (non-empty list of distinct non-empty
    strings), ``parts`` (a list of known, distinct part names), ``n_values`` (the parts'
    width), ``features`` (non-empty string), ``required_parts`` (list, a subset of
    ``parts``), optional ``metrics`` (dict; ``metrics.algorithm`` a string,
    ``metrics.accuracy`` a number or null, ``metrics.predict_ms`` a number >= 0,
    ``metrics.selection_reason`` one printable line, ``metrics.settings.motion`` with a positive
    ``window_s`` and a whole ``n_frames`` >= 4), optional ``versions`` (dict of strings),
    ``created`` and ``source`` (strings); format 1 also ``sha256`` (64 lowercase hex digits:
    a format-1 bundle without it has nothing to check its model against). Other keys are
    ignored.

    Returns:
        ``meta`` (unchanged).

    Raises:
        BundleError: naming the field and what is wrong with it.
    """
    if not isinstance(meta, dict):
        raise BundleError('%s: bad metadata: %s must be a JSON object, got %s'
                          % (path, META_MEMBER, type(meta).__name__))
    fmt = meta.get('format')
    if not _is_int(fmt) or fmt not in READABLE_FORMATS:
        raise BundleError('%s: bundle format %s, this version reads %s' % (
            path, brief(fmt), ' and '.join(str(f) for f in READABLE_FORMATS)))
    if fmt == 1 and not (isinstance(meta.get('sha256'), str) and _HEX64.match(meta['sha256'])):
        raise BundleError('%s: format 1 bundle without a model checksum (sha256 %s) in its metadata; '
                          'it cannot be checked, so it is refused: retrain it' % (path, brief(meta.get('sha256'))))
    _string_list(meta, 'classes', path)
    parts = _string_list(meta, 'parts', path)
    try:
        layout = Layout(parts)
    except LayoutError as exc:
        _fail(path, 'parts', str(exc))
    if meta.get('n_values') != layout.n_values or not _is_int(meta.get('n_values')):
        _fail(path, 'n_values', 'must be %d for parts %s, got %s' % (layout.n_values, ','.join(parts),
                                                                  brief(meta.get('n_values'))))
    if not isinstance(meta.get('features'), str) or not meta['features']:
        _fail(path, 'features', 'must be a feature kind name, got %s' % brief(meta.get('features')))
    required = _string_list(meta, 'required_parts', path, allow_empty=True)
    extra = [p for p in required if p not in parts]
    if extra:
        _fail(path, 'required_parts', 'names %s, which parts %s lacks' % (','.join(extra), ','.join(parts)))
    metrics = meta.get('metrics', {})
    if not isinstance(metrics, dict):
        _fail(path, 'metrics', 'must be an object, got %s' % brief(metrics))
    if metrics.get('algorithm') is not None and not isinstance(metrics['algorithm'], str):
        _fail(path, 'metrics.algorithm', 'must be a string, got %s' % brief(metrics['algorithm']))
    if metrics.get('accuracy') is not None and not _is_number(metrics['accuracy']):
        _fail(path, 'metrics.accuracy', 'must be a number, got %s' % brief(metrics['accuracy']))
    cost = metrics.get('predict_ms')
    if cost is not None and not (_is_number(cost) and cost >= 0):
        _fail(path, 'metrics.predict_ms', 'must be a number >= 0, got %s' % brief(cost))
    reason = metrics.get('selection_reason')
    if reason is not None and not (isinstance(reason, str) and len(reason) <= MAX_REASON_CHARS
                                   and reason.isprintable()):
        _fail(path, 'metrics.selection_reason', 'must be one printable line of at most %d characters, got %s'
              % (MAX_REASON_CHARS, brief(reason)))
    settings = metrics.get('settings', {})
    if not isinstance(settings, dict):
        _fail(path, 'metrics.settings', 'must be an object, got %s' % brief(settings))
    if 'motion' in settings:
        motion = settings['motion']
        if not isinstance(motion, dict):
            _fail(path, 'metrics.settings.motion', 'must be an object, got %s' % brief(motion))
        if not _is_number(motion.get('window_s')) or motion['window_s'] <= 0:
            _fail(path, 'metrics.settings.motion.window_s', 'must be a number > 0, got %s'
                  % brief(motion.get('window_s')))
        if not _is_int(motion.get('n_frames')) or motion['n_frames'] < 4:
            _fail(path, 'metrics.settings.motion.n_frames', 'must be a whole number >= 4, got %s'
                  % brief(motion.get('n_frames')))
    versions = meta.get('versions', {})
    if not isinstance(versions, dict) or not all(isinstance(v, str) for v in versions.values()):
        _fail(path, 'versions', 'must be an object of version strings, got %s' % brief(versions))
    for field in ('created', 'source'):
        if meta.get(field) is not None and not isinstance(meta[field], str):
            _fail(path, field, 'must be a string, got %s' % brief(meta[field]))
    return meta
