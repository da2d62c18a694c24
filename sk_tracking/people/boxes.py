"""People as boxes in the picture: the boxes the finders hand the tracker and their geometry.

:class:`Box` (pixels), :class:`PersonDetection` (one person found in a frame: a face box,
found or estimated from the body, and the body's box), the overlap and distances the
tracker matches them by, the body region MediaPipe runs on (:func:`body_region`), where
a body puts its head (:func:`head_box`) and the square tiles the detectors see a wide
frame in (:func:`square_tiles`). No ROS, no models.
"""

import collections
from typing import Any, List, Tuple

import numpy as np

from sk_tracking.core.errors import ConfigurationError

#: Body region around a face, in face widths (x) and face heights (y) from the face box.
#: Wide enough for outstretched forearms, high enough for wrists above the head.
BODY_HALF_WIDTH_FACES = 3.0
BODY_ABOVE_FACES = 2.5
BODY_BELOW_FACES = 9.0

Box = collections.namedtuple('Box', ['x', 'y', 'w', 'h'])
Box.__doc__ = """An axis-aligned box in pixels: top-left corner x, y and size w, h."""

PersonDetection = collections.namedtuple('PersonDetection', ['face', 'score', 'body', 'face_found'],
                                         defaults=(None, True))
PersonDetection.__doc__ = """One person found in a frame.

Attributes:
    face: the face :class:`Box` (pixels): the face detector's, or where the body
        detector puts the head when no face was found.
    score: the best detector score (0..1).
    body: the whole body's :class:`Box` (pixels) when the body detector found it, else None.
    face_found: False when the face box is only where the body puts the head.
"""

#: Head on the upper body's axis: this fraction of the shoulder -> upper-circle radius
#: above the shoulders, a face this many radii wide (registry video: 0.24-0.36, 0.27-0.45).
HEAD_ALONG_UPPER = 0.30
FACE_PER_UPPER = 0.33


class PeopleError(ConfigurationError):
    """A bad tracker or detector setting; the message names it."""


def iou(a: Box, b: Box) -> float:
    """Intersection over union of two :class:`Box` values (0 when they do not overlap)."""
    ix = max(0.0, min(a.x + a.w, b.x + b.w) - max(a.x, b.x))
    iy = max(0.0, min(a.y + a.h, b.y + b.h) - max(a.y, b.y))
    inter = ix * iy
    union = a.w * a.h + b.w * b.h - inter
    return inter / union if union > 0 else 0.0


def body_region(face: Box, width: int, height: int) -> Box:
    """The crop, clipped to the image, in which a person's arms and torso lie.

    Args:
        face: the face :class:`Box` in pixels.
        width, height: image size in pixels.

    Returns:
        A :class:`Box` of integer pixels with w, h >= 1.
    """
    cx = face.x + face.w / 2.0
    x0 = int(max(0, np.floor(cx - BODY_HALF_WIDTH_FACES * face.w)))
    x1 = int(min(width, np.ceil(cx + BODY_HALF_WIDTH_FACES * face.w)))
    y0 = int(max(0, np.floor(face.y - BODY_ABOVE_FACES * face.h)))
    y1 = int(min(height, np.ceil(face.y + BODY_BELOW_FACES * face.h)))
    x0 = min(x0, width - 1)
    y0 = min(y0, height - 1)
    return Box(x0, y0, max(1, x1 - x0), max(1, y1 - y0))


def head_box(detection: Any) -> Box:
    """Where the face of a body detection (:class:`sk_tracking.people.body_detector.BodyDetection`:
    its keypoints in pixels) lies: a square :class:`Box` in pixels."""
    shoulders, upper = detection.keypoints[2], detection.keypoints[3]
    radius = float(np.hypot(*(upper - shoulders)))
    centre = shoulders + HEAD_ALONG_UPPER * (upper - shoulders)
    side = max(2.0, FACE_PER_UPPER * radius)
    return Box(float(centre[0] - side / 2.0), float(centre[1] - side / 2.0), side, side)


def square_tiles(width: int, height: int) -> List[Tuple[int, int, int]]:
    """Square tiles (x, y, side) of the shorter side covering an image, overlapping by half."""
    side = min(width, height)
    long_px = max(width, height)
    starts = list(range(0, long_px - side + 1, max(1, side // 2)))
    if starts[-1] != long_px - side:
        starts.append(long_px - side)
    if width >= height:
        return [(x, 0, side) for x in starts]
    return [(0, y, side) for y in starts]


def shifted(box: Box, dx: float, dy: float) -> Box:
    """``box`` moved by (dx, dy) pixels."""
    return Box(box.x + dx, box.y + dy, box.w, box.h)


def centre_distance(a: Box, b: Box) -> float:
    """Pixels between the centres of two boxes."""
    return float(np.hypot(centre_x(a) - centre_x(b), centre_y(a) - centre_y(b)))


def centre_x(box: Box) -> float:
    """The x of a box's centre, pixels."""
    return box.x + box.w / 2.0


def centre_y(box: Box) -> float:
    """The y of a box's centre, pixels."""
    return box.y + box.h / 2.0
