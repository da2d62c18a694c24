"""What a dataset CSV's header row says: the layout of its value columns.

``class,x1,y1,z1,v1,...,xN,yN,zN,vN`` (:meth:`sk_tracking.perception.layout.Layout.csv_header`),
or, for a motion dataset (metadata ``kind: motion``), ``n_frames`` frames of landmarks per
row. :func:`check_header` is the reader's check (:func:`sk_tracking.data.dataset.scan`);
:func:`header_layout` and :func:`describe_header` name a header in the writer's refusals.

This module is plain Python; it never imports rospy or mediapipe."""

from typing import Any, List, Mapping, Optional, Sequence, Tuple

from sk_tracking.data.project import DatasetError
from sk_tracking.perception.layout import Layout, LayoutError


def header_layout(header: Sequence[str], parts: Optional[Sequence[str]] = None) -> Optional[Layout]:
    """The layout a CSV header row describes, or None when the header is not a dataset's.

    Args:
        header: the first row, split into fields.
        parts: the parts from the metadata, when known (84 values fit either hand).
    """
    if not header or header[0] != 'class':
        return None
    try:
        layout = Layout.from_width(len(header) - 1, parts)
    except LayoutError:
        return None
    return layout if header == layout.csv_header() else None


def describe_header(header: Sequence[str], parts: Optional[Sequence[str]] = None) -> str:
    """A human-readable description of a header row, for refusal messages."""
    layout = header_layout(header, parts)
    if layout is not None:
        return layout.describe()
    if not header:
        return 'an empty header'
    return 'a header of %d columns starting %s' % (len(header), ','.join(header[:3]))


def _meta_parts(meta: Optional[Mapping[str, Any]]) -> Optional[Tuple[str, ...]]:
    """The metadata's parts as a tuple, or None; DatasetError when they are not a list of names."""
    parts = meta.get('parts') if meta else None
    if parts in (None, []):
        return None
    if not isinstance(parts, list) or not all(isinstance(p, str) for p in parts):
        raise DatasetError('metadata parts must be a list of part names, got %r' % (parts,))
    return tuple(parts)


def _motion_frames(meta: Optional[Mapping[str, Any]]) -> int:
    """Frames per row of a motion dataset (metadata ``kind: motion``), 0 otherwise."""
    if not meta or meta.get('kind') != 'motion':
        return 0
    n_frames = meta.get('n_frames')
    if isinstance(n_frames, bool) or not isinstance(n_frames, int) or n_frames < 1:
        raise DatasetError('a motion dataset needs n_frames >= 1 in its metadata, got %r' % (n_frames,))
    return n_frames


def _column_names(n_landmarks: int) -> List[str]:
    return ['%s%d' % (c, i) for i in range(1, n_landmarks + 1) for c in 'xyzv']


def check_header(header: Sequence[str], meta: Optional[Mapping[str, Any]],
                 parts: Optional[Sequence[str]]) -> Layout:
    """The layout of a dataset's header row, checked against its metadata.

    Args:
        header: the first row, split into fields.
        meta: the metadata dict, or None (a bare CSV).
        parts: the parts asked for (``--parts``), or None; with metadata they must agree.

    Raises:
        DatasetError: saying what is wrong (no ``class`` column, a width no layout has,
            a column name out of place, parts or ``n_frames`` the metadata contradicts).
    """
    if not header:
        raise DatasetError('the file is empty (no header)')
    if header[0] != 'class':
        raise DatasetError('the first column must be "class", got %r' % header[0])
    n_values = len(header) - 1
    meta_parts = _meta_parts(meta)
    n_frames = _motion_frames(meta)
    try:
        if n_frames:
            layout = Layout(meta_parts or ('right_hand',))
            expected = ['class'] + _column_names(n_frames * layout.n_landmarks)
            if n_values != n_frames * layout.n_values:
                raise DatasetError('%d values per row, but n_frames %d of %s needs %d'
                                   % (n_values, n_frames, ','.join(layout.parts), n_frames * layout.n_values))
        else:
            if meta_parts:
                layout = Layout.from_width(n_values, meta_parts)
                if parts is not None and Layout(parts) != layout:
                    raise DatasetError('--parts %s disagree with the metadata, which says %s'
                                       % (','.join(Layout(parts).parts), ','.join(layout.parts)))
            else:
                layout = Layout.from_width(n_values, parts)
            expected = layout.csv_header()
    except LayoutError as exc:
        raise DatasetError('header: %s' % exc) from None
    if header != expected:
        bad = next(i for i, (a, b) in enumerate(zip(header, expected)) if a != b)
        raise DatasetError('column %d is %r, expected %r' % (bad + 1, header[bad], expected[bad]))
    return layout
