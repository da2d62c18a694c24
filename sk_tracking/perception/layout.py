"""The fixed landmark layout shared by the Holistic message, the CSV files and the models.

A layout is an ordered tuple of parts. Each part has a fixed number of landmarks and
every landmark has four values (x, y, z, visibility), so the same parts always give an
``H_Key`` of the same length: a missing part is zero-filled and flagged absent, never
skipped and never left over from an earlier frame.

This module is plain numpy; it never imports rospy or mediapipe.
"""

from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from sk_tracking.core.errors import DataError

#: Landmarks per part, as MediaPipe's legacy solutions return them.
PART_SIZES = {
    'right_hand': 21,
    'left_hand': 21,
    'pose': 33,
    'face': 468,
}

#: The canonical order of parts (the original project's: right hand, left hand, pose).
PART_ORDER = ('right_hand', 'left_hand', 'pose', 'face')

#: Values per landmark: x, y, z, visibility.
VALUES_PER_LANDMARK = 4

#: Parts a message carries when nothing else is said (the original launch defaults).
DEFAULT_PARTS = ('right_hand', 'left_hand', 'pose')

# Value ranges a real detection stays inside, per part (checked by check_ranges).
#
# MediaPipe normalises x and y to [0, 1] by the image size, but it also places landmarks
# it predicts outside the image. Measured with mediapipe 0.10.21 (holistic, hands and
# pose; every still and every video frame of ../shared/media and .cache/media, plus
# crops of the full-body photos down to head and shoulders):
#   hands  x, y in [-0.03, 0.95], |z| <= 0.21
#   face   x, y in [0.05, 1.07],  |z| <= 0.17  (a face half out of the frame)
#   pose   x in [-0.66, 1.48], y in [0.01, 4.43], |z| <= 2.1  (the ankles of a
#          head-and-shoulders view are predicted far below the frame)
#   visibility in [0.0004, 1.0] (pose); hands and face carry none (0)
# The bounds leave room beyond that (hands and face: half an image; pose: about twice
# the largest excursion), since a dropped frame stops the robot; what they catch is
# garbage: pixel units, uninitialised or overflowing values (1e308), wrong fields.

#: (lowest, highest) x and y per part, in image widths and heights.
XY_RANGE = {'right_hand': (-0.5, 1.5), 'left_hand': (-0.5, 1.5), 'face': (-0.5, 1.5), 'pose': (-7.0, 8.0)}
#: Largest |z| per part (relative depth, on roughly the scale of x).
Z_ABS_MAX = {'right_hand': 1.0, 'left_hand': 1.0, 'face': 1.0, 'pose': 5.0}
#: Visibility is a probability.
VISIBILITY_RANGE = (0.0, 1.0)


class LayoutError(DataError):
    """Raised when parts or values do not fit a layout."""


# "Nobody" is never a class (DESIGN.md): a part that is absent, all zero, or has every
# landmark in one point is no detection of a person. MediaPipe never returns such a part;
# it is what a frame without a person, a zero-filled part or a broken sender looks like.
# Recording, training and classification all ask :func:`part_problem` and
# :meth:`Layout.frame_problems`, so they agree on what "nobody" is.

#: A part whose landmarks all lie within this many image widths in x and image heights
#: in y of each other is one point, not a detection (a tenth of a pixel on a
#: 1000-pixel image). The smallest real part seen here is far wider: a hand a few
#: pixels across spans about 0.003, a whole pose about 0.1.
POINT_TOLERANCE = 1e-4

#: :func:`part_problem`'s answers.
ABSENT = 'absent'
ALL_ZERO = 'all zero'
ONE_POINT = 'one point'

#: :meth:`Layout.frame_problems`' answer for a frame in which no part is a detection.
NOBODY = 'nobody found'


def part_problem(values: Optional[np.ndarray]) -> Union[str, np.ndarray]:
    """Why one part's landmarks are no detection of a person, '' when they are one.

    The one check of "is this part empty or degenerate" that the recorder, the trainer
    and the detector share.

    Args:
        values: None (the part is absent), an (n, 4) array of one part's landmarks, or
            an (rows, n, 4) array of the same part in many frames.

    Returns:
        :data:`ABSENT` for None; per frame :data:`ALL_ZERO` when every value is 0,
        :data:`ONE_POINT` when every landmark's x and y lie within
        :data:`POINT_TOLERANCE` of one point, else ''. A str for one frame, an array
        of str for many.
    """
    if values is None:
        return ABSENT
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim < 2 or arr.shape[-1] != VALUES_PER_LANDMARK:
        raise LayoutError('a part needs landmarks of shape (n, 4), got %s' % (arr.shape,))
    zero = ~arr.any(axis=(-2, -1))
    xy = arr[..., :2]
    spread = (xy.max(axis=-2) - xy.min(axis=-2)).max(axis=-1) if arr.shape[-2] else np.zeros(arr.shape[:-2])
    out = np.where(zero, ALL_ZERO, np.where(spread <= POINT_TOLERANCE, ONE_POINT, ''))
    return str(out) if out.ndim == 0 else out


def parse_parts(parts: Union[str, Sequence[str]]) -> Tuple[str, ...]:
    """Returns a validated tuple of part names.

    Args:
        parts: a comma-separated string ("right_hand,pose") or a sequence of names.

    Raises:
        LayoutError: on an empty list, an unknown name or a repeated name.
    """
    if isinstance(parts, str):
        names = [p.strip() for p in parts.split(',') if p.strip()]
    elif isinstance(parts, (list, tuple)):
        names = [str(p).strip() for p in parts]
    else:
        raise LayoutError('parts must be a list of part names or "a,b", got %r' % (parts,))
    if not names:
        raise LayoutError('no parts given: choose from %s' % ', '.join(PART_ORDER))
    for name in names:
        if name not in PART_SIZES:
            raise LayoutError('unknown part %r: choose from %s' % (name, ', '.join(PART_ORDER)))
    if len(set(names)) != len(names):
        raise LayoutError('part listed twice in %s' % ','.join(names))
    return tuple(names)


class Layout:
    """An ordered set of parts and the flat vector it maps to.

    Args:
        parts: part names (see :data:`PART_SIZES`), in the order they appear in H_Key.
    """

    def __init__(self, parts: Union[str, Sequence[str]] = DEFAULT_PARTS) -> None:
        self.parts = parse_parts(parts)
        self.sizes = tuple(PART_SIZES[p] for p in self.parts)
        self.n_landmarks = sum(self.sizes)
        self.n_values = self.n_landmarks * VALUES_PER_LANDMARK
        self._slices: Dict[str, slice] = {}
        start = 0
        for part, size in zip(self.parts, self.sizes):
            stop = start + size * VALUES_PER_LANDMARK
            self._slices[part] = slice(start, stop)
            start = stop

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Layout) and self.parts == other.parts

    def __hash__(self) -> int:
        return hash(self.parts)

    def __repr__(self) -> str:
        return 'Layout(%s)' % ','.join(self.parts)

    def describe(self) -> str:
        """A short human-readable description, e.g. 'right_hand,pose (54 landmarks, 216 values)'."""
        return '%s (%d landmarks, %d values)' % (','.join(self.parts), self.n_landmarks, self.n_values)

    def slice_of(self, part: str) -> slice:
        """The slice of H_Key that holds ``part``.

        Raises:
            LayoutError: if the layout does not contain ``part``.
        """
        try:
            return self._slices[part]
        except KeyError:
            raise LayoutError('layout %s has no part %r' % (','.join(self.parts), part)) from None

    def column_names(self) -> List[str]:
        """The CSV value columns: x1, y1, z1, v1, ..., xN, yN, zN, vN."""
        names: List[str] = []
        for i in range(1, self.n_landmarks + 1):
            names.extend(('x%d' % i, 'y%d' % i, 'z%d' % i, 'v%d' % i))
        return names

    def csv_header(self) -> List[str]:
        """The full CSV header row of the original project: class, x1, y1, ..."""
        return ['class'] + self.column_names()

    def pack(self, landmarks: Mapping[str, Any]) -> Tuple[np.ndarray, List[bool]]:
        """Builds the flat H_Key vector and the presence flags.

        Args:
            landmarks: mapping part -> array-like of shape (n, 4), or None for a part that
                was not detected. Parts outside the layout are ignored.

        Returns:
            (h_key, present): a float64 array of length ``n_values`` and a list of bools,
            one per part. Absent parts are zero-filled.

        Raises:
            LayoutError: if a detected part has the wrong shape.
        """
        h_key = np.zeros(self.n_values, dtype=np.float64)
        present = []
        for part, size in zip(self.parts, self.sizes):
            values = landmarks.get(part)
            if values is None:
                present.append(False)
                continue
            arr = np.asarray(values, dtype=np.float64)
            if arr.shape != (size, VALUES_PER_LANDMARK):
                raise LayoutError('part %s needs shape (%d, 4), got %s' % (part, size, arr.shape))
            h_key[self._slices[part]] = arr.ravel()
            present.append(True)
        return h_key, present

    def unpack(self, h_key: Any, present: Optional[Sequence[Any]] = None) -> Dict[str, Optional[np.ndarray]]:
        """Splits a flat H_Key into per-part (n, 4) arrays, None for absent parts.

        Args:
            h_key: sequence of ``n_values`` finite numbers.
            present: optional per-part flags; when given, absent parts come back as None.

        Raises:
            LayoutError: on a wrong length, non-finite values, presence flags of the
                wrong length, or a part flagged absent whose values are not all zero (the
                sender mixed frames up: absent parts are zero-filled, never left over).
        """
        arr = self.check_values(h_key)
        if present is not None and len(present) != len(self.parts):
            raise LayoutError('present has %d flags for %d parts (%s)'
                              % (len(present), len(self.parts), ','.join(self.parts)))
        out: Dict[str, Optional[np.ndarray]] = {}
        for i, (part, size) in enumerate(zip(self.parts, self.sizes)):
            if present is not None and not present[i]:
                if arr[self._slices[part]].any():
                    raise LayoutError('part %s is flagged absent but has non-zero values' % part)
                out[part] = None
            else:
                out[part] = arr[self._slices[part]].reshape(size, VALUES_PER_LANDMARK)
        return out

    def frame_problems(self, rows: Any, present: Optional[Sequence[Any]] = None,
                       required_parts: Sequence[str] = ()) -> Union[str, np.ndarray]:
        """Why each frame holds nobody to record, train on or classify; '' for a person.

        A frame holds nobody when a required part is missing (``missing PART``) or
        degenerate (``degenerate PART``: flagged present but all zero, or every landmark
        in one point), when any other part is degenerate (a broken detection), or, with
        no required part, when no part is a detection at all (:data:`NOBODY`).

        Args:
            rows: one H_Key (``n_values`` numbers) or an array (n_rows, ``n_values``).
            present: per-part presence flags (one list, or one per row); None: a part
                whose values are all zero is absent (CSV rows carry no flags).
            required_parts: parts that must each be a detection.

        Returns:
            a str for one H_Key, else an array of str, one per row.

        Raises:
            LayoutError: on a wrong width, wrong flags or a required part outside the layout.
        """
        arr = np.asarray(rows, dtype=np.float64)
        single = arr.ndim == 1
        arr = np.atleast_2d(arr)
        if arr.ndim != 2 or arr.shape[1] != self.n_values:
            raise LayoutError('rows have %d values, layout %s needs %d'
                              % (arr.shape[-1], ','.join(self.parts), self.n_values))
        flags = None
        if present is not None:
            flags = np.atleast_2d(np.asarray(present, dtype=bool))
            if flags.shape != (arr.shape[0], len(self.parts)):
                raise LayoutError('present has %d flags for %d parts (%s)'
                                  % (flags.shape[-1], len(self.parts), ','.join(self.parts)))
        for part in required_parts:
            self.slice_of(part)
        found = {}  # part -> per row: 'ok', 'missing' or 'degenerate'
        for i, (part, size) in enumerate(zip(self.parts, self.sizes)):
            problem = part_problem(arr[:, self._slices[part]].reshape(len(arr), size, VALUES_PER_LANDMARK))
            flagged = flags[:, i] if flags is not None else problem != ALL_ZERO
            found[part] = np.where(~flagged, 'missing', np.where(problem == '', 'ok', 'degenerate'))
        out = np.full(len(arr), '', dtype=object)
        anyone = np.zeros(len(arr), dtype=bool)
        for part in self.parts:
            anyone |= found[part] == 'ok'
        for part in self.parts:  # a degenerate part anywhere is a broken detection
            out = np.where((out == '') & (found[part] == 'degenerate'), 'degenerate ' + part, out)
        for part in reversed(tuple(required_parts)):  # the first required part's problem wins
            out = np.where(found[part] == 'missing', 'missing ' + part,
                           np.where(found[part] == 'degenerate', 'degenerate ' + part, out))
        out = np.where((out == '') & ~anyone, NOBODY, out)
        return str(out[0]) if single else out.astype(str)

    def frame_problem(self, landmarks: Mapping[str, Any], required_parts: Sequence[str] = ()) -> str:
        """:meth:`frame_problems` of one frame given as a dict part -> (n, 4) array or None."""
        h_key, present = self.pack(landmarks)
        return str(self.frame_problems(h_key, present, required_parts))  # one H_Key: one str

    def check_values(self, h_key: Any) -> np.ndarray:
        """Returns ``h_key`` as a float64 array after checking its length and finiteness.

        Raises:
            LayoutError: naming the expected and actual length, or the first bad index.
        """
        arr = np.asarray(h_key, dtype=np.float64)
        if arr.ndim != 1 or arr.shape[0] != self.n_values:
            raise LayoutError('H_Key has %d values, layout %s needs %d'
                              % (arr.size, ','.join(self.parts), self.n_values))
        finite = np.isfinite(arr)
        if not finite.all():
            bad = int(np.argmin(finite))
            raise LayoutError('H_Key value %d is %r (not finite)' % (bad, float(arr[bad])))
        return arr

    def check_ranges(self, landmarks: Mapping[str, Any]) -> None:
        """Refuses parts whose values no real detection has (see :data:`XY_RANGE`).

        A part that is present but has every x and y exactly 0 is refused too: that is a
        zero-filled absent part with a wrong flag, not a person in the image corner.

        Args:
            landmarks: dict part -> (n, 4) array or None, as :meth:`unpack` returns.

        Raises:
            LayoutError: naming the part, the value, the landmark and the allowed range.
        """
        for part in self.parts:
            arr = landmarks.get(part)
            if arr is None:
                continue
            arr = np.asarray(arr, dtype=np.float64)
            if not arr[:, :2].any():
                raise LayoutError('part %s is flagged present but every x and y is 0 (a zero-filled part '
                                  'is not a detection)' % part)
            lo, hi = XY_RANGE[part]
            for column, name, low, high in ((0, 'x', lo, hi), (1, 'y', lo, hi),
                                            (2, 'z', -Z_ABS_MAX[part], Z_ABS_MAX[part]),
                                            (3, 'visibility',) + VISIBILITY_RANGE):
                values = arr[:, column]
                outside = (values < low) | (values > high)
                if outside.any():
                    i = int(np.argmax(outside))
                    raise LayoutError('part %s: %s of landmark %d is %.6g, outside [%g, %g]'
                                      % (part, name, i, values[i], low, high))

    @classmethod
    def from_width(cls, n_values: int, parts: Optional[Union[str, Sequence[str]]] = None) -> 'Layout':
        """The layout for a CSV or message of ``n_values`` numbers.

        Args:
            n_values: number of landmark values (CSV columns without ``class``).
            parts: the parts when known; then the width is only checked.

        Raises:
            LayoutError: when the width fits no combination, or fits several (84 values
                is either hand) and ``parts`` does not say which.
        """
        if parts is not None:
            layout = cls(parts)
            if layout.n_values != n_values:
                raise LayoutError('%d values do not fit parts %s, which need %d'
                                  % (n_values, ','.join(layout.parts), layout.n_values))
            return layout
        candidates = [c for c in candidate_layouts() if c.n_values == n_values]
        if not candidates:
            raise LayoutError('%d values fit no combination of parts (%s)'
                              % (n_values, ', '.join('%s=%d' % (p, 4 * PART_SIZES[p]) for p in PART_ORDER)))
        if len(candidates) > 1:
            raise LayoutError('%d values fit several layouts (%s): say which with --parts'
                              % (n_values, ' or '.join(','.join(c.parts) for c in candidates)))
        return candidates[0]


def candidate_layouts() -> List['Layout']:
    """Every layout whose parts keep the canonical order (15 of them)."""
    out = []
    for mask in range(1, 2 ** len(PART_ORDER)):
        parts = [p for i, p in enumerate(PART_ORDER) if mask & (1 << i)]
        out.append(Layout(parts))
    return out
