"""Class paths of bundles saved before the subpackage layout, and their migration on load.

A skops model records, for every object, the module and class it was built from. Bundles
trained while the library was one flat package name ``sk_tracking.features`` and
``sk_tracking.motion``; those classes now live in :mod:`sk_tracking.learning.features` and
:mod:`sk_tracking.learning.motion_features`. Rather than keep the old modules importable,
the loader rewrites those paths in the model's schema (after its checksum has been
checked, before its types are checked against the allow-list), so an old bundle loads as
the same model and the allow-list names only classes that exist.
"""

import io
import json
import zipfile

#: Old class path -> the class path it has today.
MOVED = {
    'sk_tracking.features.NormalisedFeatures': 'sk_tracking.learning.features.NormalisedFeatures',
    'sk_tracking.features.RawFeatures': 'sk_tracking.learning.features.RawFeatures',
    'sk_tracking.motion.MotionFeatures': 'sk_tracking.learning.motion_features.MotionFeatures',
}

_SCHEMA = 'schema.json'


def _rename(node, renamed):
    if isinstance(node, dict):
        module, cls = node.get('__module__'), node.get('__class__')
        if isinstance(module, str) and isinstance(cls, str):
            new = MOVED.get('%s.%s' % (module, cls))
            if new is not None:
                node['__module__'] = new.rsplit('.', 1)[0]
                renamed.add('%s.%s' % (module, cls))
        for value in node.values():
            _rename(value, renamed)
    elif isinstance(node, list):
        for value in node:
            _rename(value, renamed)


def migrate(model_bytes):
    """Rewrites moved class paths in a skops model.

    Args:
        model_bytes: the bytes of a ``.skops`` archive.

    Returns:
        (bytes, renamed): the archive with today's class paths (the same bytes when
        nothing moved) and the sorted old paths it renamed.

    Raises:
        ValueError: the archive or its schema cannot be read.
    """
    with zipfile.ZipFile(io.BytesIO(model_bytes)) as archive:
        members = [(info, archive.read(info)) for info in archive.infolist()]
    schema = dict(members).get(next((i for i, _ in members if i.filename == _SCHEMA), None))
    if schema is None:
        raise ValueError('no %s in the model archive' % _SCHEMA)
    tree = json.loads(schema)
    renamed = set()
    _rename(tree, renamed)
    if not renamed:
        return model_bytes, []
    out = io.BytesIO()
    with zipfile.ZipFile(out, 'w', compression=zipfile.ZIP_DEFLATED) as archive:
        for info, data in members:
            archive.writestr(info, json.dumps(tree).encode() if info.filename == _SCHEMA else data)
    return out.getvalue(), sorted(renamed)
