"""Model bundles: a trained pipeline with everything needed to trust and use it.

A bundle is one zip file (``<name>.skbundle``) holding

- ``model.skops``: the fitted pipeline (features step, scaler, classifier) saved with
  skops, which rebuilds objects from a description instead of running pickle code, and
  loads only types on an allow-list (:data:`TRUSTED_TYPES` plus skops' own defaults);
- ``meta.json``: format, classes, parts and feature kind, the parts a frame must carry,
  metrics, library versions, creation time (checked against :func:`validate_meta`'s
  schema before anything uses it);
- ``SHA256SUMS``: the SHA-256 of ``meta.json`` and of ``model.skops``, in the format
  ``sha256sum -c`` reads. The bundle's own checksum (:attr:`Bundle.sha256`, what
  ``model_sha256`` / ``--sha256`` compare against) is the SHA-256 of this member, so it
  covers the metadata as well as the model.

Bundles of format 1 (written before the metadata was covered) have no ``SHA256SUMS``;
their ``meta.json`` holds the model's SHA-256. They still load, with their metadata
validated and cross-checked against the model, and a warning asks for a retrain; one
without a model checksum is refused.

Every member is bounded in size before it is read (:data:`MAX_META_BYTES`,
:data:`MAX_MODEL_BYTES`), so a small file that inflates to gigabytes is refused at once.

It is written to a temporary file in the target folder and renamed into place, so a
reader never sees half a bundle. Loading refuses a bundle whose checksum does not match,
one outside the data directory unless asked for explicitly, one holding a type off the
allow-list, and (:meth:`Bundle.check_layout`) one whose parts the data does not carry.
Every refusal is a :class:`BundleError` with one line saying why.
"""

import collections
import datetime
import hashlib
import io
import json
import math
import os
import platform
import re
import zipfile
import zlib

import numpy as np

from sk_tracking.data.dataset import expand_data_dir
from sk_tracking.learning import class_paths
from sk_tracking.perception.layout import Layout, LayoutError

FORMAT = 2
#: Formats this version reads (1: checksum over the model only).
READABLE_FORMATS = (1, 2)
EXTENSION = '.skbundle'
MODELS_SUBDIR = 'models'
_MODEL_MEMBER = 'model.skops'
_META_MEMBER = 'meta.json'
_SUMS_MEMBER = 'SHA256SUMS'

#: Largest ``meta.json`` read (classes, metrics and a few confusion matrices fit in far less).
MAX_META_BYTES = 1 << 20
#: Largest ``model.skops`` read, and largest total of the arrays inside it; a random
#: forest on the full holistic layout is a few MB.
MAX_MODEL_BYTES = 256 << 20
_MAX_SUMS_BYTES = 4096
_LIMITS = {_META_MEMBER: MAX_META_BYTES, _MODEL_MEMBER: MAX_MODEL_BYTES, _SUMS_MEMBER: _MAX_SUMS_BYTES}

#: Types outside skops' defaults that bundles may hold (skops already trusts
#: scikit-learn's estimators and numpy/scipy basics). Complete at import: every type the
#: package's trainers produce (``sk_tracking.learning.training.ALGORITHMS`` with every kind of
#: ``sk_tracking.learning.features.FEATURES``) is here, whatever else has been imported.
TRUSTED_TYPES = (
    'sk_tracking.learning.features.NormalisedFeatures',
    'sk_tracking.learning.features.RawFeatures',
    'sk_tracking.learning.motion_features.MotionFeatures',
    'sklearn.tree._tree.Tree',
    'sklearn.neural_network._multilayer_perceptron.MLPClassifier',
    'sklearn.preprocessing._label.LabelBinarizer',
    'sklearn.neural_network._stochastic_optimizers.AdamOptimizer',
    'sklearn.neural_network._stochastic_optimizers.SGDOptimizer',
)

_HEX64 = re.compile(r'^[0-9a-f]{64}$')

#: The note a format-1 bundle loads with.
LEGACY_NOTE = ('bundle format 1: its metadata is not covered by the checksum; retrain it '
               '(python -m sk_tracking train, or train-motion) for a fully checked bundle')


class BundleError(ValueError):
    """A bundle cannot be written, found, trusted or used. The message says why."""


class LayoutMismatchError(BundleError, LayoutError):
    """The data does not carry the parts the bundle's model was trained on."""


def models_dir(data_dir):
    """Where bundles live: ``<data_dir>/models`` (``~`` and variables expanded)."""
    return os.path.join(expand_data_dir(data_dir), MODELS_SUBDIR)


def resolve(model, data_dir, allow_outside=False):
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


def library_versions():
    """Versions of the libraries a bundle depends on."""
    import sklearn
    import skops
    return {'python': platform.python_version(), 'numpy': np.__version__,
            'scikit-learn': sklearn.__version__, 'skops': skops.__version__}


class Bundle:
    """A loaded (or about to be saved) model bundle.

    Attributes:
        model: the fitted pipeline (features, scaler, classifier).
        classes: class names in the classifier's order.
        layout: the Layout of the rows the model reads.
        features: 'normalised', 'raw' or 'motion'.
        required_parts: parts a frame must carry (present) to be classified.
        metrics: scores it was chosen on (see ``TrainingResult.metrics``).
        versions: library versions at training time.
        created: ISO-8601 UTC time of training.
        sha256: the bundle's checksum, over metadata and model (set by save and load;
            for a format-1 bundle, over the model only).
        source: what it was trained from (a CSV path), for the record.
        path: where it was loaded from or saved to.
        format: the bundle format it was read in (:data:`FORMAT` when saved).
        notes: warnings from loading it (an old format), shown by :func:`version_warnings`.
    """

    def __init__(self, model, classes, layout, features, required_parts=(), metrics=None,
                 versions=None, created=None, source='', sha256='', path='', format=FORMAT,
                 notes=()):
        self.model = model
        self.classes = list(classes)
        self.layout = layout
        self.features = features
        self.required_parts = tuple(required_parts)
        self.metrics = metrics or {}
        self.versions = versions or library_versions()
        self.created = created or datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ')
        self.source = source
        self.sha256 = sha256
        self.path = path
        self.format = format
        self.notes = list(notes)

    @classmethod
    def from_training(cls, result, source=''):
        """A bundle of a ``training.TrainingResult``'s chosen model."""
        return cls(model=result.model, classes=[str(c) for c in result.model.classes_],
                   layout=result.layout, features=result.features,
                   required_parts=result.required_parts, metrics=result.metrics(), source=source)

    @property
    def name(self):
        base = os.path.basename(self.path or '')
        return base[:-len(EXTENSION)] if base.endswith(EXTENSION) else base

    def meta(self):
        """The ``meta.json`` document."""
        return {
            'format': FORMAT,
            'classes': self.classes,
            'parts': list(self.layout.parts),
            'n_values': self.layout.n_values,
            'features': self.features,
            'required_parts': list(self.required_parts),
            'metrics': self.metrics,
            'versions': self.versions,
            'created': self.created,
            'source': self.source,
        }

    def save(self, path, data_dir=None, allow_outside=False):
        """Writes the bundle atomically (temporary file in the same folder, then rename).

        Args:
            path: the bundle path (``.skbundle`` is appended when missing); relative
                paths are taken in ``data_dir`` when it is given.
            data_dir: the data directory the bundle must land in (checked with
                ``sk_tracking.core.paths.writable_path`` before anything is computed); None
                writes ``path`` as given (callers that chose the path themselves).
            allow_outside: accept a path outside ``data_dir`` (an explicit user choice).

        Returns:
            the path written.

        Raises:
            BundleError: if the path is outside ``data_dir`` (without ``allow_outside``)
                or cannot be written, or the metadata would not pass :func:`validate_meta`.
        """
        import skops.io as sio

        from sk_tracking.core import paths
        if not str(path).endswith(EXTENSION):
            path = str(path) + EXTENSION
        try:
            if data_dir is not None:
                path = paths.writable_path(path, expand_data_dir(data_dir), allow_outside, what='bundle')
            else:
                path = os.path.abspath(path)
        except paths.PathError as exc:
            raise BundleError(str(exc)) from None
        model_bytes = sio.dumps(self.model)
        meta_bytes = json.dumps(self.meta(), indent=2, sort_keys=True, default=_json_default).encode('utf-8')
        validate_meta(json.loads(meta_bytes), path)  # never write what load would refuse
        for member, data in ((_META_MEMBER, meta_bytes), (_MODEL_MEMBER, model_bytes)):
            if len(data) > _LIMITS[member]:
                raise BundleError('cannot write bundle %s: its %s would hold %d bytes, more than the %d '
                                  'a bundle may' % (path, member, len(data), _LIMITS[member]))
        sums = _sums_text({_META_MEMBER: meta_bytes, _MODEL_MEMBER: model_bytes})
        packed = io.BytesIO()
        with zipfile.ZipFile(packed, 'w', zipfile.ZIP_DEFLATED) as z:
            z.writestr(_META_MEMBER, meta_bytes)
            z.writestr(_MODEL_MEMBER, model_bytes)
            z.writestr(_SUMS_MEMBER, sums)
        try:
            paths.atomic_write_bytes(path, packed.getvalue())
        except paths.PathError as exc:
            raise BundleError(str(exc)) from None
        self.sha256 = hashlib.sha256(sums).hexdigest()
        self.format = FORMAT
        self.path = path
        return path

    def check_layout(self, layout):
        """Checks that data in ``layout`` carries every part the model reads.

        Raises:
            LayoutMismatchError: naming the model's layout and the data's.
        """
        missing = [p for p in self.layout.parts if p not in layout.parts]
        if missing:
            raise LayoutMismatchError(
                'model %s was trained on %s but the data carries %s (missing %s)'
                % (self.name or '(unsaved)', self.layout.describe(), layout.describe(), ','.join(missing)))

    def column_index(self, layout):
        """Indices into rows of ``layout`` that give the model's columns, in its order.

        Raises:
            LayoutMismatchError: when ``layout`` lacks a part the model needs.
        """
        self.check_layout(layout)
        return np.concatenate([np.arange(layout.n_values)[layout.slice_of(p)] for p in self.layout.parts])


def _json_default(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError('%r is not JSON serialisable' % (value,))


def _sums_text(members):
    """``SHA256SUMS`` of ``members`` (name -> bytes), in ``sha256sum`` format, sorted by name."""
    return ''.join('%s  %s\n' % (hashlib.sha256(data).hexdigest(), name)
                   for name, data in sorted(members.items())).encode('ascii')


# --- reading ---------------------------------------------------------------------------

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
        with zipfile.ZipFile(path) as z:
            infos = z.infolist()
            names = [i.filename for i in infos]
            if len(set(names)) != len(names):
                raise BundleError('%s: not a model bundle (a member appears twice)' % path)
            unknown = sorted(n for n in names if n not in _LIMITS)
            if unknown:
                raise BundleError('%s: not a model bundle (unexpected member %s)' % (path, ', '.join(unknown)[:200]))
            for needed in (_META_MEMBER, _MODEL_MEMBER):
                if needed not in names:
                    raise BundleError('%s: not a model bundle (no %s)' % (path, needed))
            members = {}
            for info in infos:
                limit = _LIMITS[info.filename]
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
    except (OSError, EOFError, ValueError, NotImplementedError, RuntimeError, zlib.error, zipfile.BadZipFile,
            zipfile.LargeZipFile) as exc:
        # zipfile raises all of these on damaged archives (truncated, bad CRC, corrupt
        # deflate stream, unknown compression method, encrypted member).
        raise BundleError('%s: not a model bundle (%s)' % (path, _short(exc))) from None


def _short(exc):
    text = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    return text[:200]


def _parse_json(data, path):
    try:
        return json.loads(data.decode('utf-8'))
    except (UnicodeDecodeError, ValueError, RecursionError) as exc:
        raise BundleError('%s: %s is not valid JSON (%s)' % (path, _META_MEMBER, _short(exc))) from None


def _check_sums(members, path):
    """The bundle checksum after checking ``SHA256SUMS`` against the members' bytes."""
    try:
        text = members[_SUMS_MEMBER].decode('ascii')
    except UnicodeDecodeError:
        raise BundleError('%s: %s is damaged (not text)' % (path, _SUMS_MEMBER)) from None
    listed = {}
    for line in text.splitlines():
        digest, sep, name = line.partition('  ')
        if not sep or not _HEX64.match(digest) or name in listed:
            raise BundleError('%s: %s is damaged (line %r)' % (path, _SUMS_MEMBER, line[:80]))
        listed[name] = digest
    if sorted(listed) != sorted((_META_MEMBER, _MODEL_MEMBER)):
        raise BundleError('%s: %s must list %s and %s, it lists %s'
                          % (path, _SUMS_MEMBER, _META_MEMBER, _MODEL_MEMBER, ', '.join(sorted(listed))[:200]))
    for name, wanted in sorted(listed.items()):
        got = hashlib.sha256(members[name]).hexdigest()
        if got != wanted:
            raise BundleError('%s: %s checksum %s does not match its metadata checksums (%s in %s); the '
                              'file was changed or damaged, refusing to load it'
                              % (path, name, got[:16], wanted[:16], _SUMS_MEMBER))
    return hashlib.sha256(members[_SUMS_MEMBER]).hexdigest()


def verify(path):
    """Reads a bundle file's members and checks sizes, checksums and metadata; loads no model.

    Returns:
        a :class:`Verified`.

    Raises:
        BundleError: with one line naming the problem.
    """
    members = _read_members(path)
    notes = []
    if _SUMS_MEMBER in members:
        # Checksums over the raw bytes first: an edited meta.json is "changed", not "bad".
        digest = _check_sums(members, path)
        meta = validate_meta(_parse_json(members[_META_MEMBER], path), path)
        if meta['format'] != FORMAT:
            raise BundleError('%s: has %s but says format %r; only format %d bundles have one'
                              % (path, _SUMS_MEMBER, meta['format'], FORMAT))
    else:
        meta = validate_meta(_parse_json(members[_META_MEMBER], path), path)
        if meta['format'] != 1:
            raise BundleError('%s: format %d bundle without %s: the file is damaged' % (path, meta['format'],
                                                                                        _SUMS_MEMBER))
        digest = hashlib.sha256(members[_MODEL_MEMBER]).hexdigest()
        if digest != meta['sha256']:
            raise BundleError('%s: model checksum %s does not match its metadata (%s); the file was changed '
                              'or damaged, refusing to load it' % (path, digest[:16], meta['sha256'][:16]))
        notes.append(LEGACY_NOTE)
    return Verified(meta, digest, meta['format'], members[_MODEL_MEMBER], notes)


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
        _fail(path, field, 'must be a list of non-empty strings, got %s' % _brief(value))
    if not value and not allow_empty:
        _fail(path, field, 'must not be empty')
    if len(set(value)) != len(value):
        _fail(path, field, 'lists a name twice')
    return value


def _brief(value):
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + '...'


def validate_meta(meta, path=''):
    """Checks a ``meta.json`` document against the bundle schema.

    Schema: ``format`` (1 or 2), ``classes`` (non-empty list of distinct non-empty
    strings), ``parts`` (a list of known, distinct part names), ``n_values`` (the parts'
    width), ``features`` (non-empty string), ``required_parts`` (list, a subset of
    ``parts``), optional ``metrics`` (dict; ``metrics.algorithm`` a string,
    ``metrics.accuracy`` a number or null, ``metrics.settings.motion`` with a positive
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
                          % (path, _META_MEMBER, type(meta).__name__))
    fmt = meta.get('format')
    if not _is_int(fmt) or fmt not in READABLE_FORMATS:
        raise BundleError('%s: bundle format %s, this version reads %s' % (
            path, _brief(fmt), ' and '.join(str(f) for f in READABLE_FORMATS)))
    if fmt == 1 and not (isinstance(meta.get('sha256'), str) and _HEX64.match(meta['sha256'])):
        raise BundleError('%s: format 1 bundle without a model checksum (sha256 %s) in its metadata; '
                          'it cannot be checked, so it is refused: retrain it' % (path, _brief(meta.get('sha256'))))
    _string_list(meta, 'classes', path)
    parts = _string_list(meta, 'parts', path)
    try:
        layout = Layout(parts)
    except LayoutError as exc:
        _fail(path, 'parts', str(exc))
    if meta.get('n_values') != layout.n_values or not _is_int(meta.get('n_values')):
        _fail(path, 'n_values', 'must be %d for parts %s, got %s' % (layout.n_values, ','.join(parts),
                                                                  _brief(meta.get('n_values'))))
    if not isinstance(meta.get('features'), str) or not meta['features']:
        _fail(path, 'features', 'must be a feature kind name, got %s' % _brief(meta.get('features')))
    required = _string_list(meta, 'required_parts', path, allow_empty=True)
    extra = [p for p in required if p not in parts]
    if extra:
        _fail(path, 'required_parts', 'names %s, which parts %s lacks' % (','.join(extra), ','.join(parts)))
    metrics = meta.get('metrics', {})
    if not isinstance(metrics, dict):
        _fail(path, 'metrics', 'must be an object, got %s' % _brief(metrics))
    if metrics.get('algorithm') is not None and not isinstance(metrics['algorithm'], str):
        _fail(path, 'metrics.algorithm', 'must be a string, got %s' % _brief(metrics['algorithm']))
    if metrics.get('accuracy') is not None and not _is_number(metrics['accuracy']):
        _fail(path, 'metrics.accuracy', 'must be a number, got %s' % _brief(metrics['accuracy']))
    settings = metrics.get('settings', {})
    if not isinstance(settings, dict):
        _fail(path, 'metrics.settings', 'must be an object, got %s' % _brief(settings))
    if 'motion' in settings:
        motion = settings['motion']
        if not isinstance(motion, dict):
            _fail(path, 'metrics.settings.motion', 'must be an object, got %s' % _brief(motion))
        if not _is_number(motion.get('window_s')) or motion['window_s'] <= 0:
            _fail(path, 'metrics.settings.motion.window_s', 'must be a number > 0, got %s'
                  % _brief(motion.get('window_s')))
        if not _is_int(motion.get('n_frames')) or motion['n_frames'] < 4:
            _fail(path, 'metrics.settings.motion.n_frames', 'must be a whole number >= 4, got %s'
                  % _brief(motion.get('n_frames')))
    versions = meta.get('versions', {})
    if not isinstance(versions, dict) or not all(isinstance(v, str) for v in versions.values()):
        _fail(path, 'versions', 'must be an object of version strings, got %s' % _brief(versions))
    for field in ('created', 'source'):
        if meta.get(field) is not None and not isinstance(meta[field], str):
            _fail(path, field, 'must be a string, got %s' % _brief(meta[field]))
    return meta


# --- loading ---------------------------------------------------------------------------

def _check_model_size(model_bytes, path):
    """Refuses a ``model.skops`` whose arrays would unpack beyond :data:`MAX_MODEL_BYTES`."""
    try:
        with zipfile.ZipFile(io.BytesIO(model_bytes)) as z:
            total = sum(i.file_size for i in z.infolist())
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, ValueError, NotImplementedError, OSError,
            RuntimeError, zlib.error) as exc:
        raise BundleError('%s: unreadable model (%s)' % (path, _short(exc))) from None
    if total > MAX_MODEL_BYTES:
        raise BundleError('%s: the model would unpack to %d bytes, more than the %d allowed; refusing it'
                          % (path, total, MAX_MODEL_BYTES))


def _check_model_against_meta(pipeline, meta, path):
    """The loaded pipeline must be what the metadata says: classes, parts, feature kind."""
    classes = list(meta['classes'])
    if [str(c) for c in getattr(pipeline, 'classes_', [])] != classes:
        raise BundleError('%s: the model\'s classes differ from its metadata' % path)
    if not (hasattr(pipeline, 'predict_proba') or hasattr(pipeline, 'decision_function')):
        raise BundleError('%s: the model gives neither probabilities nor scores' % path)
    steps = getattr(pipeline, 'named_steps', None)
    step = steps.get('features') if hasattr(steps, 'get') else None
    if step is None:
        return
    fitted_parts = getattr(step, 'layout_parts_', None)
    if fitted_parts is not None and tuple(fitted_parts) != tuple(meta['parts']):
        raise BundleError('%s: the metadata says parts %s but the model was fitted on %s'
                          % (path, ','.join(meta['parts']), ','.join(fitted_parts)))
    from sk_tracking.learning.features import FEATURES
    kind = FEATURES.get(meta['features'])
    if kind is not None and type(step) is not kind:
        raise BundleError('%s: the metadata says features %r but the model\'s feature step is %s'
                          % (path, meta['features'], type(step).__name__))


def load(model, data_dir, allow_outside=False, expected_sha256=None):
    """Loads a bundle after checking where it is, its sizes, checksums, metadata and types.

    Args:
        model: a bundle name or path (see :func:`resolve`).
        data_dir: the data directory.
        allow_outside: accept a bundle outside ``data_dir``.
        expected_sha256: when given, the bundle's checksum (:attr:`Bundle.sha256`) must
            equal it too (a checksum recorded elsewhere, so that a bundle edited together
            with its checksums is still caught).

    Returns:
        a :class:`Bundle`; ``version_warnings`` lists what the user should know.

    Raises:
        BundleError: on a missing or malformed file, a member over its size limit, a
            wrong checksum, an unsupported format, metadata off the schema or at odds
            with the model, or a type outside the allow-list.
    """
    import skops.io as sio
    path = resolve(model, data_dir, allow_outside)
    checked = verify(path)
    meta = checked.meta
    if expected_sha256 is not None and checked.sha256 != str(expected_sha256).strip().lower():
        raise BundleError('%s: bundle checksum %s does not match the expected checksum (%s); the file '
                          'was changed or replaced, refusing to load it'
                          % (path, checked.sha256[:16], str(expected_sha256)[:16]))
    _check_model_size(checked.model_bytes, path)
    notes = list(checked.notes)
    try:
        model_bytes, renamed = class_paths.migrate(checked.model_bytes)
        untrusted = [t for t in sio.get_untrusted_types(data=model_bytes) if t not in TRUSTED_TYPES]
    except Exception as exc:  # skops raises assorted errors on a damaged archive
        raise BundleError('%s: unreadable model (%s)' % (path, _short(exc))) from None
    if untrusted:
        raise BundleError('%s: the model holds types outside the allow-list: %s'
                          % (path, ', '.join(sorted(untrusted))))
    try:
        pipeline = sio.loads(model_bytes, trusted=list(TRUSTED_TYPES))
    except Exception as exc:  # as above: any failure to rebuild is "cannot load"
        raise BundleError('%s: cannot load the model (%s)' % (path, _short(exc))) from None
    _check_model_against_meta(pipeline, meta, path)
    if renamed:
        notes.append('saved before the subpackage layout (%s); loaded with today\'s class paths, '
                     'retrain or re-save it to drop this note' % ', '.join(renamed))
    bundle = Bundle(model=pipeline, classes=meta['classes'], layout=Layout(meta['parts']),
                    features=meta['features'], required_parts=meta['required_parts'],
                    metrics=meta.get('metrics') or {}, versions=meta.get('versions') or {},
                    created=meta.get('created'), source=meta.get('source') or '', sha256=checked.sha256,
                    path=path, format=checked.format, notes=notes)
    return bundle


def version_warnings(bundle):
    """Messages to show with a loaded bundle: an old bundle format, and libraries whose
    version differs from the one the bundle was made with."""
    now = library_versions()
    return list(bundle.notes) + [
        '%s %s differs from %s at training time' % (lib, now[lib], bundle.versions.get(lib))
        for lib in ('scikit-learn', 'numpy', 'skops')
        if bundle.versions.get(lib) and bundle.versions.get(lib) != now[lib]]


BundleEntry = collections.namedtuple('BundleEntry', ['path', 'meta', 'sha256', 'error', 'notes'])
BundleEntry.__doc__ = """One file of :func:`list_bundles`.

Attributes:
    path: the file.
    meta: its validated metadata, or None when ``error`` is set.
    sha256: the bundle checksum ('' on error).
    error: why it is not a usable bundle ('' when it is).
    notes: warnings (an old format).
"""


def list_bundles(data_dir):
    """The bundles in ``<data_dir>/models``, newest first, without loading any model.

    Sizes, checksums and the metadata schema are checked (no model is unpacked), so a
    listed entry says what the file holds.

    Returns:
        list of :class:`BundleEntry`.
    """
    folder = models_dir(expand_data_dir(data_dir))
    if not os.path.isdir(folder):
        return []
    out = []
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
