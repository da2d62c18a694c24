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
Every refusal is a :class:`BundleError` with one line saying why. Where bundles live (a
name or path resolved, the checked output path, the listing) is
:mod:`sk_tracking.learning.models_folder`.
"""

import datetime
import hashlib
import io
import json
import os
import platform
import zipfile
import zlib

import numpy as np

from sk_tracking.learning import class_paths
from sk_tracking.learning.bundle_format import (FORMAT, EXTENSION, MODEL_MEMBER,
                                                META_MEMBER, SUMS_MEMBER, MAX_MODEL_BYTES, MEMBER_LIMITS,
                                                BundleError, sums_text, short_error, verify, validate_meta)
from sk_tracking.learning.models_folder import output_path, resolve
from sk_tracking.perception.layout import Layout


#: Types outside skops' defaults that bundles may hold (skops already trusts
#: scikit-learn's estimators and numpy/scipy basics). Complete at import: every type the
#: package's trainers produce (``sk_tracking.learning.algorithms.ALGORITHMS`` with every kind of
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


class LayoutMismatchError(BundleError):
    """The data does not carry the parts the bundle's model was trained on."""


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
        required_parts: parts a frame must carry (present) to be classified; never
            empty: a bundle whose metadata names none (saved before training computed
            them, or by hand) requires every part of its layout.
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
        self.required_parts = tuple(required_parts) or tuple(layout.parts)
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
        """A bundle of a ``training_result.TrainingResult``'s chosen model."""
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
        try:
            if data_dir is not None:
                path = output_path(path, data_dir, allow_outside)
            else:
                path = os.path.abspath(path if str(path).endswith(EXTENSION) else str(path) + EXTENSION)
        except paths.PathError as exc:
            raise BundleError(str(exc)) from None
        model_bytes = sio.dumps(self.model)
        meta_bytes = json.dumps(self.meta(), indent=2, sort_keys=True, default=_json_default).encode('utf-8')
        validate_meta(json.loads(meta_bytes), path)  # never write what load would refuse
        for member, data in ((META_MEMBER, meta_bytes), (MODEL_MEMBER, model_bytes)):
            if len(data) > MEMBER_LIMITS[member]:
                raise BundleError('cannot write bundle %s: its %s would hold %d bytes, more than the %d '
                                  'a bundle may' % (path, member, len(data), MEMBER_LIMITS[member]))
        sums = sums_text({META_MEMBER: meta_bytes, MODEL_MEMBER: model_bytes})
        packed = io.BytesIO()
        with zipfile.ZipFile(packed, 'w', zipfile.ZIP_DEFLATED) as z:
            z.writestr(META_MEMBER, meta_bytes)
            z.writestr(MODEL_MEMBER, model_bytes)
            z.writestr(SUMS_MEMBER, sums)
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


def _check_model_size(model_bytes, path):
    """Refuses a ``model.skops`` whose arrays would unpack beyond :data:`MAX_MODEL_BYTES`."""
    try:
        with zipfile.ZipFile(io.BytesIO(model_bytes)) as z:
            total = sum(i.file_size for i in z.infolist())
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, ValueError, NotImplementedError, OSError,
            RuntimeError, zlib.error) as exc:
        raise BundleError('%s: unreadable model (%s)' % (path, short_error(exc))) from None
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
        raise BundleError('%s: unreadable model (%s)' % (path, short_error(exc))) from None
    if untrusted:
        raise BundleError('%s: the model holds types outside the allow-list: %s'
                          % (path, ', '.join(sorted(untrusted))))
    try:
        pipeline = sio.loads(model_bytes, trusted=list(TRUSTED_TYPES))
    except Exception as exc:  # as above: any failure to rebuild is "cannot load"
        raise BundleError('%s: cannot load the model (%s)' % (path, short_error(exc))) from None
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
