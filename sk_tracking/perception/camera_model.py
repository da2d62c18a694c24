"""The camera model a skeleton is placed with: intrinsics of the full input image and of each crop. No ROS.

A :class:`CameraModel` is a pinhole camera with optional lens distortion (ROS's
sensor_msgs/CameraInfo fields): the image size it describes, focal lengths ``fx``, ``fy``
and principal point ``cx``, ``cy`` in pixels, a distortion model and its coefficients.
It comes from one of three places, best first:

- a calibration file in the camera_calibration / camera_info_manager YAML format
  (:mod:`sk_tracking.perception.calibration`);
- a sensor_msgs/CameraInfo topic (:func:`model_from_camera_info`);
- without either, an ideal pinhole with the stated horizontal field of view
  (:meth:`CameraModel.from_fov`) on the **full** input image.

Whatever its origin, the model describes the full input image (the camera's picture, a
video's frame, an image message), and the frame MediaPipe sees is derived from it
(:meth:`CameraModel.for_frame`):

- a crop (``roi``, a performance's segment) keeps the focal lengths and moves the principal
  point by the crop's offset: ``cx' = cx - x``, ``cy' = cy - y``;
- a resize by ``s`` scales focal lengths and principal point alike (``fx' = s fx``,
  ``cx' = s cx``), as image_geometry does for CameraInfo's binning.

The size rule. A model whose size differs from the full frames is *scaled* to them when
both have the same aspect ratio (within :data:`ASPECT_TOLERANCE`: a driver or a video
that resized the calibrated picture) and *refused* otherwise
(:class:`CameraModelError`: another aspect ratio means a crop the calibration does not
know about, and no rule gives its intrinsics).

Distortion is the calibration's (``plumb_bob`` / ``rational_polynomial``, or the fisheye
``equidistant``); landmark pixels are undistorted (:meth:`CameraModel.undistort`) before
the pinhole fit. A crop or a resize does not change the coefficients (they act on
normalised coordinates, ``(u - cx) / fx``).
"""

import math
import threading
from typing import Any, List, Optional, Sequence, Tuple

import numpy as np

from sk_tracking.core.errors import ConfigurationError

#: Distortion models and the numbers of coefficients each takes (CameraInfo's names).
DISTORTION_MODELS = {'plumb_bob': (4, 5, 8), 'rational_polynomial': (8,), 'equidistant': (4,)}
#: Largest image side, focal length and principal point offset a model may have, pixels: far
#: beyond any camera, and small enough that the fit's arithmetic stays finite.
MAX_SIZE_PX = 1 << 16
MAX_FOCAL_PX = 1e7
#: Most rounds of the iterative undistortion of a pixel.
UNDISTORT_ITERATIONS = 50
#: Relative difference of two aspect ratios still taken as "the same picture, resized".
ASPECT_TOLERANCE = 0.01


class CameraModelError(ConfigurationError):
    """Intrinsics that cannot describe the frames (a bad calibration, a size that does not fit)."""


def _finite(*values: Any) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in values)


class CameraModel:
    """A pinhole camera (pixels) with optional distortion, for images of one size.

    Args:
        width, height: the image size it describes, pixels (> 0).
        fx, fy: focal lengths, pixels (> 0).
        cx, cy: principal point, pixels.
        distortion_model: a key of :data:`DISTORTION_MODELS` ('plumb_bob' for none).
        distortion: its coefficients (empty or all zero: none).
        origin: where it came from, for logs ("horizontal_fov_deg 60", "calibration file X").

    Raises:
        CameraModelError: a size, focal length or distortion that cannot be used.
    """

    def __init__(self, width: float, height: float, fx: float, fy: float, cx: float, cy: float,
                 distortion_model: str = 'plumb_bob', distortion: Sequence[float] = (), origin: str = '') -> None:
        if not (_finite(width, height) and 0 < width <= MAX_SIZE_PX and 0 < height <= MAX_SIZE_PX):
            raise CameraModelError('camera image size must be positive and at most %d px, got %rx%r'
                                   % (MAX_SIZE_PX, width, height))
        if not (_finite(fx, fy) and 0 < fx <= MAX_FOCAL_PX and 0 < fy <= MAX_FOCAL_PX):
            raise CameraModelError('camera focal lengths must be in (0, %g] px, got fx=%r fy=%r'
                                   % (MAX_FOCAL_PX, fx, fy))
        if not (_finite(cx, cy) and abs(cx) <= MAX_FOCAL_PX and abs(cy) <= MAX_FOCAL_PX):
            raise CameraModelError('camera principal point must be finite and within %g px, got cx=%r cy=%r'
                                   % (MAX_FOCAL_PX, cx, cy))
        distortion = tuple(float(v) for v in distortion)
        if distortion_model not in DISTORTION_MODELS:
            raise CameraModelError('distortion model must be one of %s, got %r'
                                   % (', '.join(DISTORTION_MODELS), distortion_model))
        if any(distortion) and len(distortion) not in DISTORTION_MODELS[distortion_model]:
            raise CameraModelError('distortion model %s takes %s coefficients, got %d' % (
                distortion_model, ' or '.join(str(n) for n in DISTORTION_MODELS[distortion_model]), len(distortion)))
        if not _finite(*distortion):
            raise CameraModelError('distortion coefficients must be finite, got %r' % (distortion,))
        self.width, self.height = int(width), int(height)
        self.fx, self.fy, self.cx, self.cy = float(fx), float(fy), float(cx), float(cy)
        self.distortion_model = distortion_model
        self.distortion = distortion if any(distortion) else ()
        self.origin = origin

    @classmethod
    def from_fov(cls, width: float, height: float, horizontal_fov_deg: float,
                 origin: Optional[str] = None) -> 'CameraModel':
        """The ideal pinhole whose ``width`` spans ``horizontal_fov_deg`` (square pixels, centred).

        Raises:
            CameraModelError: a size or a field of view out of range ((0, 180) degrees).
        """
        if not (_finite(horizontal_fov_deg) and 0.0 < horizontal_fov_deg < 180.0):
            raise CameraModelError('parameter horizontal_fov_deg must be in (0, 180) degrees, got %r'
                                   % (horizontal_fov_deg,))
        if not (_finite(width) and width > 0):
            raise CameraModelError('camera image size must be positive, got %rx%r' % (width, height))
        f = (width / 2.0) / math.tan(math.radians(horizontal_fov_deg) / 2.0)
        return cls(width, height, f, f, width / 2.0, height / 2.0,
                   origin=origin or 'horizontal_fov_deg %g on the full %dx%d image' % (horizontal_fov_deg, width,
                                                                                       height))

    @property
    def size(self) -> Tuple[Any, Any]:
        """(width, height) in pixels."""
        return self.width, self.height

    @property
    def k(self) -> List[float]:
        """The camera matrix, row-major (CameraInfo's K)."""
        return [self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0]

    @property
    def p(self) -> List[float]:
        """The projection matrix of a monocular camera, row-major (CameraInfo's P)."""
        return [self.fx, 0.0, self.cx, 0.0, 0.0, self.fy, self.cy, 0.0, 0.0, 0.0, 1.0, 0.0]

    def _with(self, width: float, height: float, fx: float, fy: float, cx: float, cy: float) -> 'CameraModel':
        return CameraModel(width, height, fx, fy, cx, cy, self.distortion_model, self.distortion, self.origin)

    def cropped(self, x: float, y: float, width: float, height: float) -> 'CameraModel':
        """The model of the ``width`` x ``height`` crop whose top-left pixel is (x, y)."""
        return self._with(width, height, self.fx, self.fy, self.cx - x, self.cy - y)

    def resized(self, width: float, height: float) -> 'CameraModel':
        """The model of the same picture resized to ``width`` x ``height``."""
        sx, sy = width / self.width, height / self.height
        return self._with(width, height, self.fx * sx, self.fy * sy, self.cx * sx, self.cy * sy)

    def fitted_to(self, width: float, height: float) -> 'CameraModel':
        """The model of full frames of ``width`` x ``height`` (the size rule of the module docstring).

        Raises:
            CameraModelError: the frames have another aspect ratio than the model.
        """
        if (width, height) == self.size:
            return self
        ratio, own = width / height, self.width / self.height
        if abs(ratio - own) > ASPECT_TOLERANCE * own:
            raise CameraModelError(
                'the camera model (%s) is for %dx%d images, the frames are %dx%d: another aspect ratio, '
                'which no resize explains' % (self.origin or 'calibration', self.width, self.height, width, height))
        return self.resized(width, height)

    def for_frame(self, width: float, height: float, region: Any = None) -> 'CameraModel':
        """The model of a frame of ``width`` x ``height`` cut from the full image at ``region``.

        Args:
            width, height: the frame's (MediaPipe's) image size, pixels.
            region: ``sources.Region`` (x, y, full_width, full_height) of the frame in the
                full input image, or None when the frame is the full image.

        Raises:
            CameraModelError: see :meth:`fitted_to`.
        """
        if region is None:
            return self.fitted_to(width, height)
        return self.fitted_to(region.full_width, region.full_height).cropped(region.x, region.y, width, height)

    def undistort(self, pixels: Any) -> np.ndarray:
        """Pixels (n, 2) as an ideal pinhole with the same fx, fy, cx, cy would see them."""
        pixels = np.asarray(pixels, np.float64)
        if not self.distortion or not len(pixels):
            return pixels
        import cv2
        k = np.array(self.k, np.float64).reshape(3, 3)
        d = np.array(self.distortion, np.float64)
        points = pixels.reshape(-1, 1, 2)
        # Iterated to convergence: OpenCV's default 5 rounds leave tenths of a pixel near the corners.
        criteria = (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, UNDISTORT_ITERATIONS, 1e-9)
        if self.distortion_model == 'equidistant':
            out = cv2.fisheye.undistortPoints(points, k, d, P=k, criteria=criteria)
        else:
            out = cv2.undistortPointsIter(points, k, d, np.eye(3), k, criteria)  # R: no rectification
        return out.reshape(-1, 2)

    def describe(self) -> str:
        """One line for logs: size, focal lengths, principal point, origin."""
        return '%dx%d fx %.1f fy %.1f cx %.1f cy %.1f%s (%s)' % (
            self.width, self.height, self.fx, self.fy, self.cx, self.cy,
            ' %s %d coefficients' % (self.distortion_model, len(self.distortion)) if self.distortion else '',
            self.origin or 'given')

    def __eq__(self, other: object) -> bool:
        return isinstance(other, CameraModel) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def _key(self) -> Tuple[Any, ...]:
        return (self.width, self.height, self.fx, self.fy, self.cx, self.cy, self.distortion_model, self.distortion)

    def __repr__(self) -> str:
        return 'CameraModel(%s)' % self.describe()


def model_from_camera_info(width: int, height: int, distortion_model: str, d: Sequence[float], k: Sequence[float],
                           binning_x: int = 0, binning_y: int = 0, roi: Sequence[int] = (0, 0, 0, 0),
                           origin: str = 'camera_info') -> Optional[CameraModel]:
    """The model of the images a sensor_msgs/CameraInfo describes, or None when it is uncalibrated.

    CameraInfo's K is for the full ``width`` x ``height`` picture; the images published
    with it are its ``roi`` (x_offset, y_offset, width, height; all 0: the full picture),
    binned by ``binning_x``, ``binning_y`` (0 or 1: none), as image_geometry reads it.

    Args:
        width, height, distortion_model, d, k, binning_x, binning_y: the message's fields.
        roi: (x_offset, y_offset, width, height) of the message's roi.

    Returns:
        a :class:`CameraModel`, or None for an all-zero K (ROS's "uncalibrated camera").

    Raises:
        CameraModelError: fields that do not describe a camera (a message to drop).
    """
    k = list(k)
    if len(k) != 9:
        raise CameraModelError('K must be 9 numbers, got %d' % len(k))
    if not _finite(*k):
        raise CameraModelError('K must hold finite numbers, got %s' % (k,))
    if not any(k):
        return None
    if k[1] != 0.0 or k[3] != 0.0 or k[6] != 0.0 or k[7] != 0.0 or k[8] != 1.0:
        raise CameraModelError('K must be [fx 0 cx; 0 fy cy; 0 0 1] (no skew), got %s' % (k,))
    model = CameraModel(width, height, k[0], k[4], k[2], k[5], distortion_model or 'plumb_bob', tuple(d),
                        origin=origin)
    x, y, w, h = (int(v) for v in roi)
    if w or h:
        if not (w > 0 and h > 0 and x + w <= width and y + h <= height):
            raise CameraModelError('roi %s does not lie inside the %dx%d picture' % ((x, y, w, h), width, height))
        model = model.cropped(x, y, w, h)
    bx, by = max(int(binning_x), 1), max(int(binning_y), 1)
    if bx > 1 or by > 1:
        model = model.resized(model.width // bx, model.height // by)
    return model


#: The suffix of image_transport's compressed topic (its CameraInfo is beside the base topic).
COMPRESSED_SUFFIX = '/compressed'


def camera_info_topic_for(image_topic: str) -> str:
    """The CameraInfo topic beside a (resolved) image topic: its namespace + ``camera_info``.

    A compressed transport's topic (``.../image_raw/compressed``) counts as its base topic.
    """
    if image_topic.endswith(COMPRESSED_SUFFIX) and len(image_topic) > len(COMPRESSED_SUFFIX):
        image_topic = image_topic[:-len(COMPRESSED_SUFFIX)]
    namespace = image_topic.rsplit('/', 1)[0] if '/' in image_topic else ''
    return namespace + '/camera_info' if namespace or image_topic.startswith('/') else 'camera_info'


class FrameIntrinsics:
    """Which camera model each frame's skeleton is placed with (thread-safe).

    Args:
        horizontal_fov_deg: the field of view of the full input image when no
            calibration is known.
        calibration: a :class:`CameraModel` of the full input image (a calibration
            file), or None.

    Raises:
        CameraModelError: on a field of view out of range.
    """

    def __init__(self, horizontal_fov_deg: float = 60.0, calibration: Optional[CameraModel] = None) -> None:
        CameraModel.from_fov(640, 480, horizontal_fov_deg)  # refuses a bad field of view now
        self.horizontal_fov_deg = horizontal_fov_deg
        self._lock = threading.Lock()
        self._calibration = calibration

    @property
    def calibration(self) -> Optional[CameraModel]:
        """The model of the full input image from a calibration, or None (the field of view)."""
        with self._lock:
            return self._calibration

    def set_calibration(self, model: Optional[CameraModel]) -> None:
        """A new model of the full input image (a CameraInfo message); None: back to the field of view."""
        with self._lock:
            self._calibration = model

    def for_frame(self, width: float, height: float, region: Any = None) -> CameraModel:
        """The :class:`CameraModel` of a ``width`` x ``height`` frame cut at ``region`` (see CameraModel.for_frame).

        Raises:
            CameraModelError: the calibration does not fit the frames.
        """
        model = self.calibration
        if model is None:
            full = (region.full_width, region.full_height) if region is not None else (width, height)
            model = CameraModel.from_fov(full[0], full[1], self.horizontal_fov_deg)
        return model.for_frame(width, height, region)
