"""Model bundles: a trained pipeline with everything needed to trust and use it.

A bundle is one zip file (``<name>.skbundle``) holding

- ``model.skops``: the fitted pipeline (features step, scaler, classifier) saved with
  skops, which rebuilds objects from a description instead of running pickle code, and
  loads only types on an allow-list (:data:`TRUSTED_TYPES` plus skops' own defaults);
- ``meta.json``: format, classes, parts and feature kind, the parts a frame must carry,
  metrics, library versions, creation time, and the SHA-256 of ``model.skops``.

It is written to a temporary file in the target folder and renamed into place, so a
reader never sees half a bundle. Loading refuses a bundle whose checksum does not match,
one outside the data directory unless asked for explicitly, one holding a type off the
allow-list, and (:meth:`Bundle.check_layout`) one whose parts the data does not carry.
"""

import datetime
import hashlib
import json
import os
import platform
import tempfile
import zipfile

import numpy as np

from sk_tracking.dataset import expand_data_dir
from sk_tracking.layout import Layout, LayoutError

FORMAT = 1
EXTENSION = '.skbundle'
MODELS_SUBDIR = 'models'
_MODEL_MEMBER = 'model.skops'
_META_MEMBER = 'meta.json'

#: Types outside skops' defaults that bundles may hold (skops already trusts
#: scikit-learn's estimators and numpy/scipy basics).
TRUSTED_TYPES = [
    'sk_tracking.features.NormalisedFeatures',
    'sk_tracking.features.RawFeatures',
    'sklearn.tree._tree.Tree',
]


class BundleError(ValueError):
    """A bundle cannot be written, found, trusted or used. The message says why."""


class LayoutMismatchError(BundleError, LayoutError):
    """The data does not carry the parts the bundle's model was trained on."""


def trust_type(name):
    """Adds a fully qualified type name to :data:`TRUSTED_TYPES` (for new algorithms)."""
    if name not in TRUSTED_TYPES:
        TRUSTED_TYPES.append(name)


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
        features: 'normalised' or 'raw'.
        required_parts: parts a frame must carry (present) to be classified.
        metrics: scores it was chosen on (see ``TrainingResult.metrics``).
        versions: library versions at training time.
        created: ISO-8601 UTC time of training.
        sha256: checksum of the saved model (set by save and load).
        source: what it was trained from (a CSV path), for the record.
        path: where it was loaded from or saved to.
    """

    def __init__(self, model, classes, layout, features, required_parts=(), metrics=None,
                 versions=None, created=None, source='', sha256='', path=''):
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
            'sha256': self.sha256,
        }

    def save(self, path):
        """Writes the bundle atomically (temporary file in the same folder, then rename).

        Returns:
            the path written.

        Raises:
            BundleError: if the folder cannot be created or written.
        """
        import skops.io as sio
        if not path.endswith(EXTENSION):
            path += EXTENSION
        folder = os.path.dirname(os.path.abspath(path))
        model_bytes = sio.dumps(self.model)
        self.sha256 = hashlib.sha256(model_bytes).hexdigest()
        meta = json.dumps(self.meta(), indent=2, sort_keys=True, default=_json_default)
        try:
            os.makedirs(folder, exist_ok=True)
            fd, tmp = tempfile.mkstemp(prefix='.' + os.path.basename(path) + '.', dir=folder)
            try:
                with os.fdopen(fd, 'wb') as f:
                    with zipfile.ZipFile(f, 'w', zipfile.ZIP_DEFLATED) as z:
                        z.writestr(_META_MEMBER, meta)
                        z.writestr(_MODEL_MEMBER, model_bytes)
                    f.flush()
                    os.fsync(f.fileno())
                os.replace(tmp, path)
            except BaseException:
                if os.path.exists(tmp):
                    os.unlink(tmp)
                raise
        except OSError as exc:
            raise BundleError('cannot write bundle %s: %s' % (path, exc)) from None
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


def read_meta(path):
    """The metadata of a bundle file, without loading its model.

    Raises:
        BundleError: when the file is missing or not a bundle.
    """
    try:
        with zipfile.ZipFile(path) as z:
            return json.loads(z.read(_META_MEMBER).decode('utf-8'))
    except FileNotFoundError:
        raise BundleError('%s: no such bundle' % path) from None
    except (OSError, KeyError, ValueError, zipfile.BadZipFile) as exc:
        raise BundleError('%s: not a model bundle (%s)' % (path, exc)) from None


def load(model, data_dir, allow_outside=False, expected_sha256=None):
    """Loads a bundle after checking where it is, its checksum and the types it holds.

    Args:
        model: a bundle name or path (see :func:`resolve`).
        data_dir: the data directory.
        allow_outside: accept a bundle outside ``data_dir``.
        expected_sha256: when given, the model's checksum must equal it too (a checksum
            recorded elsewhere, so that a bundle edited together with its metadata is
            still caught).

    Returns:
        a :class:`Bundle`.

    Raises:
        BundleError: on a missing or malformed file, a wrong checksum, an unsupported
            format, or a type outside the allow-list.
    """
    import skops.io as sio
    path = resolve(model, data_dir, allow_outside)
    meta = read_meta(path)
    try:
        with zipfile.ZipFile(path) as z:
            model_bytes = z.read(_MODEL_MEMBER)
    except (OSError, KeyError, zipfile.BadZipFile) as exc:
        raise BundleError('%s: not a model bundle (%s)' % (path, exc)) from None
    if meta.get('format') != FORMAT:
        raise BundleError('%s: bundle format %r, this version reads %d' % (path, meta.get('format'), FORMAT))
    digest = hashlib.sha256(model_bytes).hexdigest()
    for label, wanted in (('its metadata', meta.get('sha256')), ('the expected checksum', expected_sha256)):
        if wanted is not None and digest != wanted:
            raise BundleError('%s: model checksum %s does not match %s (%s); the file was changed '
                              'or damaged, refusing to load it' % (path, digest[:16], label, str(wanted)[:16]))
    try:
        untrusted = [t for t in sio.get_untrusted_types(data=model_bytes) if t not in TRUSTED_TYPES]
    except Exception as exc:  # skops raises assorted errors on a damaged archive
        raise BundleError('%s: unreadable model (%s)' % (path, exc)) from None
    if untrusted:
        raise BundleError('%s: the model holds types outside the allow-list: %s'
                          % (path, ', '.join(sorted(untrusted))))
    try:
        pipeline = sio.loads(model_bytes, trusted=list(TRUSTED_TYPES))
    except Exception as exc:
        raise BundleError('%s: cannot load the model (%s)' % (path, exc)) from None
    try:
        layout = Layout(meta['parts'])
        classes = [str(c) for c in meta['classes']]
    except (KeyError, LayoutError) as exc:
        raise BundleError('%s: bad metadata (%s)' % (path, exc)) from None
    if [str(c) for c in getattr(pipeline, 'classes_', [])] != classes:
        raise BundleError('%s: the model\'s classes differ from its metadata' % path)
    return Bundle(model=pipeline, classes=classes, layout=layout, features=meta.get('features', ''),
                  required_parts=meta.get('required_parts', ()), metrics=meta.get('metrics', {}),
                  versions=meta.get('versions', {}), created=meta.get('created'),
                  source=meta.get('source', ''), sha256=digest, path=path)


def version_warnings(bundle):
    """Messages for libraries whose version differs from the one the bundle was made with."""
    now = library_versions()
    return ['%s %s differs from %s at training time' % (lib, now[lib], bundle.versions.get(lib))
            for lib in ('scikit-learn', 'numpy', 'skops')
            if bundle.versions.get(lib) and bundle.versions.get(lib) != now[lib]]


def list_bundles(data_dir):
    """The bundles in ``<data_dir>/models``, newest first, without loading any model.

    Returns:
        list of (path, meta) pairs; meta is None for a file that is not a readable bundle.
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
            meta = read_meta(path)
        except BundleError:
            meta = None
        out.append((path, meta))
    out.sort(key=lambda pm: ((pm[1] or {}).get('created') or '', pm[0]), reverse=True)
    return out

