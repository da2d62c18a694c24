"""Honest image geometry for the hand demos: normalised image points and a pinhole K.

MediaPipe gives no depth in metres, so what the demos publish about the image stays in
the image: points as fractions of its width and height, and a camera matrix built
from the image size and a stated field of view (not a calibration).
"""

import math
from typing import Iterable, List, Sequence, Tuple

from sk_tracking.core.errors import ConfigurationError

__all__ = ['ImageGeometryError', 'normalised_points', 'pinhole_matrices']


class ImageGeometryError(ConfigurationError):
    """A field of view or an image size that cannot describe a camera."""


def normalised_points(points_px: Iterable[Sequence[float]], width: float, height: float) -> List[Tuple[float, float]]:
    """Pixel points -> normalised image coordinates.

    Args:
        points_px: iterable of (x, y) in pixels, origin at the top-left corner.
        width, height: image size in pixels, both > 0.

    Returns:
        list of (u, v): u = x / width, v = y / height, so 0..1 across the image (x right,
        y down, as in an optical frame).

    Raises:
        ImageGeometryError: width or height not positive.
    """
    if not (width > 0 and height > 0):
        raise ImageGeometryError('image size must be positive, got %sx%s' % (width, height))
    return [(float(x) / width, float(y) / height) for x, y in points_px]


def pinhole_matrices(width: float, height: float, horizontal_fov_deg: float) -> Tuple[List[float], List[float]]:
    """Camera matrix K and projection P of an ideal pinhole camera (square pixels).

    fx = fy = (width / 2) / tan(horizontal_fov / 2), principal point at the image centre.

    Args:
        width, height: image size in pixels, both > 0.
        horizontal_fov_deg: horizontal field of view in degrees, in (0, 180).

    Returns:
        (K, P): row-major lists of 9 and 12 floats, as sensor_msgs/CameraInfo wants them.

    Raises:
        ImageGeometryError: a size or a field of view out of range.
    """
    if not (width > 0 and height > 0):
        raise ImageGeometryError('image size must be positive, got %sx%s' % (width, height))
    if not (isinstance(horizontal_fov_deg, (int, float)) and 0.0 < horizontal_fov_deg < 180.0):
        raise ImageGeometryError('parameter horizontal_fov_deg must be in (0, 180) degrees, got %r'
                                 % (horizontal_fov_deg,))
    f = (width / 2.0) / math.tan(math.radians(horizontal_fov_deg) / 2.0)
    cx, cy = width / 2.0, height / 2.0
    k = [f, 0.0, cx, 0.0, f, cy, 0.0, 0.0, 1.0]
    p = [f, 0.0, cx, 0.0, 0.0, f, cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    return k, p
