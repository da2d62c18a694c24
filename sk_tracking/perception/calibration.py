"""Camera calibration files (camera_calibration / camera_info_manager YAML), read strictly.

No ROS, but for rospkg (a file lookup, no master) when a URL names a package.

The format camera_calibration's ``cameracalibrator.py`` writes and camera_info_manager
reads (``camera_info_url``)::

    image_width: 1768
    image_height: 994
    camera_name: sports_cam
    camera_matrix: {rows: 3, cols: 3, data: [fx, 0, cx, 0, fy, cy, 0, 0, 1]}
    distortion_model: plumb_bob
    distortion_coefficients: {rows: 1, cols: 5, data: [k1, k2, p1, p2, k3]}
    rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
    projection_matrix: {rows: 3, cols: 4, data: [fx', 0, cx', 0, 0, fy', cy', 0, 0, 0, 1, 0]}

``image_width``, ``image_height`` and ``camera_matrix`` are required; the others are
optional, checked when present (a key not in the format is refused: a typo would
otherwise be ignored silently). The file is read through ``core.config_files.load_yaml``
(a regular file, bounded, no duplicate keys or aliases); every problem is one line that
names the parameter, the file and the key. The skeleton uses K and the distortion; R and P
(a stereo pair's rectification) are checked but not used.

The file is named as camera_info_manager takes it: ``file:///abs/path``,
``package://PKG/path`` (``path`` inside ROS package PKG, found by rospkg on
``ROS_PACKAGE_PATH``, as camera_info_manager resolves it) or a plain path.
"""

import math
import os
from typing import Any

from sk_tracking.core.config_files import brief, load_yaml
from sk_tracking.perception.camera_model import DISTORTION_MODELS, CameraModel, CameraModelError

#: Parameter that names a calibration file (camera_info_manager's name for it).
PARAMETER = 'camera_info_url'
REQUIRED_KEYS = ('image_width', 'image_height', 'camera_matrix')
OPTIONAL_KEYS = ('camera_name', 'distortion_model', 'distortion_coefficients', 'rectification_matrix',
                 'projection_matrix')
#: Matrix keys and their (rows, cols); None: any (the distortion's 1 x n).
MATRIX_SHAPES = {'camera_matrix': (3, 3), 'distortion_coefficients': None, 'rectification_matrix': (3, 3),
                 'projection_matrix': (3, 4)}
FILE_PREFIX = 'file://'
PACKAGE_PREFIX = 'package://'


class CalibrationError(CameraModelError):
    """A calibration file that cannot be used; the message names the parameter, file and key."""


def package_file(url: str, parameter: str = PARAMETER) -> str:
    """The path of ``package://PKG/path``: ``path`` in ROS package PKG (rospkg's lookup).

    Raises:
        CalibrationError: naming the parameter: no package or no file in the URL, a package
            rospkg does not find on ROS_PACKAGE_PATH, or no rospkg at all.
    """
    package, _, inside = url[len(PACKAGE_PREFIX):].partition('/')
    if not package or not inside.strip('/'):
        raise CalibrationError('parameter %s: a package URL is package://PKG/path/in/it, got %s'
                               % (parameter, brief(url)))
    try:
        import rospkg
    except ImportError:
        raise CalibrationError('parameter %s: %s needs rospkg to find package %s (not installed)'
                               % (parameter, brief(url), package)) from None
    try:
        root = rospkg.RosPack().get_path(package)
    except rospkg.ResourceNotFound:
        raise CalibrationError('parameter %s: no ROS package %s on ROS_PACKAGE_PATH (%s), in %s'
                               % (parameter, package, os.environ.get('ROS_PACKAGE_PATH') or 'not set',
                                  brief(url))) from None
    return os.path.join(root, inside.lstrip('/'))


def calibration_path(url: str, parameter: str = PARAMETER) -> str:
    """The path of a ``camera_info_url``: ``file:///abs/path``, ``package://PKG/path`` or a plain path.

    Raises:
        CalibrationError: another scheme (``http://``: not read here), or a package URL
            that does not resolve (:func:`package_file`).
    """
    if not isinstance(url, str) or not url.strip():
        raise CalibrationError('parameter %s must name a calibration file, got %s' % (parameter, brief(url)))
    url = url.strip()
    if '\0' in url:
        raise CalibrationError('parameter %s: a path cannot hold a NUL character, got %s' % (parameter, brief(url)))
    if url.startswith(FILE_PREFIX):
        return url[len(FILE_PREFIX):]
    if url.startswith(PACKAGE_PREFIX):
        return package_file(url, parameter)
    if '://' in url:
        raise CalibrationError('parameter %s: only file://, package:// URLs and plain paths are read, got %s'
                               % (parameter, brief(url)))
    return url


def _number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _matrix(data, key, fail):
    """The data list of matrix ``key`` after checking rows, cols and numbers."""
    entry = data[key]
    if not isinstance(entry, dict) or set(entry) != {'rows', 'cols', 'data'}:
        fail('%s must be a mapping of rows, cols and data, got %s' % (key, brief(entry)))
    rows, cols, values = entry['rows'], entry['cols'], entry['data']
    shape = MATRIX_SHAPES[key]
    if shape is None:
        if isinstance(rows, bool) or rows != 1 or isinstance(cols, bool) or not isinstance(cols, int) or cols < 0:
            fail('%s must be 1 row of n columns, got rows %s, cols %s' % (key, brief(rows), brief(cols)))
    elif (rows, cols) != shape or isinstance(rows, bool) or isinstance(cols, bool):
        fail('%s must be %dx%d, got rows %s, cols %s' % (key, shape[0], shape[1], brief(rows), brief(cols)))
    if not isinstance(values, list) or len(values) != rows * cols:
        fail('%s.data must be a list of %d numbers (rows x cols), got %s' % (key, rows * cols, brief(values)))
    if not all(_number(v) for v in values):
        fail('%s.data must hold finite numbers only, got %s' % (key, brief(values)))
    return [float(v) for v in values]


def calibration_from_data(data: Any, where: str, parameter: str = PARAMETER) -> CameraModel:
    """The :class:`CameraModel` of parsed calibration YAML (see the module docstring).

    Args:
        data: the parsed document.
        where: the file, for messages.

    Raises:
        CalibrationError: naming the parameter, ``where`` and the key.
    """
    def fail(text):
        raise CalibrationError('parameter %s: %s: %s' % (parameter, where, text))

    if not isinstance(data, dict):
        fail('not a calibration (a mapping of image_width, image_height, camera_matrix, ...), got %s' % brief(data))
    unknown = sorted(str(k) for k in data if k not in REQUIRED_KEYS + OPTIONAL_KEYS)
    if unknown:
        fail('unknown key %s (the camera_calibration format has %s)'
             % (brief(unknown[0]), ', '.join(REQUIRED_KEYS + OPTIONAL_KEYS)))
    missing = [k for k in REQUIRED_KEYS if k not in data]
    if missing:
        fail('%s is missing' % missing[0])
    width, height = data['image_width'], data['image_height']
    for key, value in (('image_width', width), ('image_height', height)):
        if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
            fail('%s must be a whole number of pixels > 0, got %s' % (key, brief(value)))
    name = data.get('camera_name', '')
    if not isinstance(name, str):
        fail('camera_name must be a string, got %s' % brief(name))
    k = _matrix(data, 'camera_matrix', fail)
    fx, _, cx, _, fy, cy = k[:6]
    if not (fx > 0 and fy > 0):
        fail('camera_matrix: the focal lengths (data[0], data[4]) must be > 0, got %g, %g' % (fx, fy))
    if k[1] != 0.0:
        fail('camera_matrix: a skew (data[1] = %g) is not supported' % k[1])
    if k[3] != 0.0 or k[6:] != [0.0, 0.0, 1.0]:
        fail('camera_matrix must be [fx, 0, cx, 0, fy, cy, 0, 0, 1], got %s' % brief(k))
    if not (0.0 <= cx <= width and 0.0 <= cy <= height):
        fail('camera_matrix: the principal point (%g, %g) lies outside the %dx%d image' % (cx, cy, width, height))
    model_name = data.get('distortion_model', 'plumb_bob')
    if model_name not in DISTORTION_MODELS:
        fail('distortion_model must be one of %s, got %s' % (', '.join(DISTORTION_MODELS), brief(model_name)))
    distortion = _matrix(data, 'distortion_coefficients', fail) if 'distortion_coefficients' in data else []
    if any(distortion) and len(distortion) not in DISTORTION_MODELS[model_name]:
        fail('distortion_coefficients: %s takes %s coefficients, got %d' % (
            model_name, ' or '.join(str(n) for n in DISTORTION_MODELS[model_name]), len(distortion)))
    if 'rectification_matrix' in data:
        r = _matrix(data, 'rectification_matrix', fail)
        rows = [r[0:3], r[3:6], r[6:9]]
        for i in range(3):
            for j in range(3):
                dot = sum(a * b for a, b in zip(rows[i], rows[j]))
                if abs(dot - (1.0 if i == j else 0.0)) > 1e-3:
                    fail('rectification_matrix must be a rotation, got %s' % brief(r))
    if 'projection_matrix' in data:
        p = _matrix(data, 'projection_matrix', fail)
        if not (p[0] > 0 and p[5] > 0) or p[8:] != [0.0, 0.0, 1.0, 0.0]:
            fail('projection_matrix must be [fx, 0, cx, Tx, 0, fy, cy, Ty, 0, 0, 1, 0] with fx, fy > 0, got %s'
                 % brief(p))
    return CameraModel(width, height, fx, fy, cx, cy, model_name, distortion,
                       origin='calibration %s%s' % (where, ' (%s)' % name if name else ''))


def load_calibration(url: str, parameter: str = PARAMETER) -> CameraModel:
    """The :class:`CameraModel` of a calibration file (``file://``, ``package://`` URL or path).

    Raises:
        CalibrationError: one line naming the parameter, the file and what is wrong
            (unreadable, not strict YAML, a key or a value out of the format).
    """
    path = calibration_path(url, parameter)

    def error(text):
        return CalibrationError('parameter %s: %s' % (parameter, text))

    return calibration_from_data(load_yaml(path, error, 'the camera calibration'), path, parameter)
