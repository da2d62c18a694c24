"""Feature transformers that turn flat landmark rows into classifier inputs.

Both are scikit-learn transformers, so the chosen one is a step of the saved pipeline
and a model always sees its features computed the same way in training and live.

- :class:`RawFeatures`: the landmark values as they are (the original project's input).
  A model on raw values learns *where* in the image the person stands.
- :class:`NormalisedFeatures`: each hand relative to its wrist and divided by its palm
  length; the pose relative to the centre of the shoulders and hips and divided by the
  torso length. The result does not change when the person moves across the image or
  towards the camera.

Rows are in the layout's order (``x, y, z, visibility`` per landmark, parts in
``Layout.parts`` order). A part that is absent in a row (all of its values zero, as the
recorder and ``Layout.pack`` write it) stays all zero.
"""

import numpy as np
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils.validation import check_array, check_is_fitted

from sk_tracking.perception.landmarks import Hand, Pose
from sk_tracking.perception.layout import VALUES_PER_LANDMARK, Layout, LayoutError
# The motion transformer stays in sk_tracking.motion: saved bundles name it there.
from sk_tracking.learning.motion_features import MotionFeatures

#: Below this scale (in normalised image units) a part is treated as degenerate.
MIN_SCALE = 1e-6


class _LayoutTransformer(TransformerMixin, BaseEstimator):
    """Shared checks: the layout from ``parts`` and the row width."""

    def __init__(self, parts=None):
        self.parts = parts

    def _check_input(self, X, fitting):
        X = check_array(X, dtype=np.float64)
        if fitting:
            if self.parts is None:
                layout = Layout.from_width(X.shape[1])
            else:
                layout = Layout.from_width(X.shape[1], self.parts)
            self.layout_parts_ = layout.parts
            self.n_features_in_ = X.shape[1]
        else:
            check_is_fitted(self, 'layout_parts_')
            if X.shape[1] != self.n_features_in_:
                raise LayoutError('%s was fitted on %d values (%s), got rows of %d'
                                  % (type(self).__name__, self.n_features_in_,
                                     ','.join(self.layout_parts_), X.shape[1]))
        return X

    def fit(self, X, y=None):
        """Checks the row width against ``parts`` (or infers the parts from it).

        Args:
            X: array (n_rows, n_values) of landmark values.
            y: ignored.

        Returns:
            self.

        Raises:
            LayoutError: when the width does not fit ``parts`` or fits no single layout.
        """
        del y
        self._check_input(X, fitting=True)
        return self


class RawFeatures(_LayoutTransformer):
    """The landmark values unchanged, as the original project fed them to its models.

    Args:
        parts: the parts of a row, in order; None infers them from the row width.
    """

    def transform(self, X):
        """Returns ``X`` as a float64 array after checking its width."""
        return self._check_input(X, fitting=False).copy()


class NormalisedFeatures(_LayoutTransformer):
    """Landmarks made independent of where the person stands and how far away.

    Hands: x, y, z minus the wrist's, divided by the wrist to middle-finger-knuckle
    distance. Pose: x, y, z minus the centre of the shoulder and hip centres, divided by
    the distance between the shoulder centre and the hip centre (the torso length), or by
    the shoulder width when the hips are not visible. Visibility values pass unchanged.
    Face landmarks are taken relative to the face's own centre and divided by its extent.

    Args:
        parts: the parts of a row, in order; None infers them from the row width.
        min_hip_visibility: hips less visible than this (0..1) do not set the pose scale;
            the shoulder width does (upper-body framing).
    """

    def __init__(self, parts=None, min_hip_visibility=0.3):
        super().__init__(parts=parts)
        self.min_hip_visibility = min_hip_visibility

    def transform(self, X):
        """Normalises every row.

        Args:
            X: array (n_rows, n_values) in the fitted layout.

        Returns:
            float64 array of the same shape.

        Raises:
            LayoutError: when the width differs from the one seen in ``fit``.
        """
        X = self._check_input(X, fitting=False)
        out = np.zeros_like(X)
        layout = Layout(self.layout_parts_)
        for part in layout.parts:
            sl = layout.slice_of(part)
            block = X[:, sl].reshape(len(X), -1, VALUES_PER_LANDMARK)
            if part in ('right_hand', 'left_hand'):
                normed = _normalise_hand(block)
            elif part == 'pose':
                normed = _normalise_pose(block, self.min_hip_visibility)
            else:
                normed = _normalise_face(block)
            out[:, sl] = normed.reshape(len(X), -1)
        return out


def _present(block):
    """Rows in which the part was detected (the recorder zero-fills absent parts)."""
    return np.any(block != 0.0, axis=(1, 2))


def _rescale(block, origin, scale):
    """(block - origin) / scale on x, y, z; zero rows where the part is absent or degenerate."""
    out = np.zeros_like(block)
    ok = _present(block) & (scale > MIN_SCALE)
    safe = np.where(ok, scale, 1.0)[:, None, None]
    out[:, :, :3] = (block[:, :, :3] - origin[:, None, :]) / safe
    out[:, :, 3] = block[:, :, 3]
    out[~ok] = 0.0
    return out


def _normalise_hand(block):
    wrist = block[:, Hand.WRIST, :3]
    knuckle = block[:, Hand.MIDDLE_FINGER_MCP, :3]
    # x and y only: MediaPipe's hand z is relative depth on another scale.
    scale = np.linalg.norm(knuckle[:, :2] - wrist[:, :2], axis=1)
    return _rescale(block, wrist, scale)


def _normalise_pose(block, min_hip_visibility):
    xyz = block[:, :, :3]
    shoulders = (xyz[:, Pose.LEFT_SHOULDER] + xyz[:, Pose.RIGHT_SHOULDER]) / 2.0
    hips = (xyz[:, Pose.LEFT_HIP] + xyz[:, Pose.RIGHT_HIP]) / 2.0
    hip_visible = np.minimum(block[:, Pose.LEFT_HIP, 3], block[:, Pose.RIGHT_HIP, 3]) >= min_hip_visibility
    torso = np.linalg.norm(shoulders[:, :2] - hips[:, :2], axis=1)
    shoulder_width = np.linalg.norm(xyz[:, Pose.LEFT_SHOULDER, :2] - xyz[:, Pose.RIGHT_SHOULDER, :2], axis=1)
    origin = np.where(hip_visible[:, None], (shoulders + hips) / 2.0, shoulders)
    scale = np.where(hip_visible, torso, shoulder_width)
    return _rescale(block, origin, scale)


def _normalise_face(block):
    xy = block[:, :, :2]
    origin = block[:, :, :3].mean(axis=1)
    extent = (xy.max(axis=1) - xy.min(axis=1)).max(axis=1)
    return _rescale(block, origin, extent)


#: Feature kinds by name (the ``--features`` choice and the bundle's record). Complete
#: here, at import: every kind a trainer of the package can produce (``motion`` is
#: ``sk_tracking.motion.train_motion``'s), so what a bundle may hold never depends on what
#: else happened to be imported. ``sk_tracking.learning.bundle.TRUSTED_TYPES`` lists them all.
FEATURES = {
    'raw': RawFeatures,
    'normalised': NormalisedFeatures,
    'motion': MotionFeatures,
}


def make_features(kind, parts):
    """A new, unfitted feature transformer.

    Args:
        kind: a key of :data:`FEATURES`.
        parts: the parts of the rows it will see.

    Raises:
        ValueError: on an unknown kind.
    """
    try:
        cls = FEATURES[kind]
    except KeyError:
        raise ValueError('unknown features %r: choose from %s' % (kind, ', '.join(FEATURES))) from None
    return cls(parts=tuple(parts))
