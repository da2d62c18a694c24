"""Real hand landmarks for the hand-gesture tests: MediaPipe Hands on the shared photos.

Detection runs once per (photo, rotation) per process (``functools.lru_cache``), so
pytest files and rostest nodes share the cost. ``rotate_padded`` turns a photo by a
given angle after padding it, so the hand stays inside the frame. ``rotate_landmarks`` turns
landmarks in the image plane, ``turn_landmarks`` about the vertical axis (out of it).
"""

import functools
import math
import os

import cv2
import media
import numpy as np

from sk_tracking.perception.landmarks import Hand

FIST = 'hands/fist__tfjs_asl_f250.jpg'
INDEX_UP = 'hands/index_up__tfjs_asl_f150.jpg'
OPEN_PALMS = 'hands/open_palm_two_hands__tfjs.jpg'


def rotate_padded(image, angle_deg):
    """The image turned by ``angle_deg`` (counter-clockwise) on a canvas big enough for all of it."""
    h, w = image.shape[:2]
    theta = math.radians(angle_deg)
    new_w = int(math.ceil(abs(w * math.cos(theta)) + abs(h * math.sin(theta))))
    new_h = int(math.ceil(abs(w * math.sin(theta)) + abs(h * math.cos(theta))))
    matrix = cv2.getRotationMatrix2D((w / 2.0, h / 2.0), angle_deg, 1.0)
    matrix[0, 2] += (new_w - w) / 2.0
    matrix[1, 2] += (new_h - h) / 2.0
    return cv2.warpAffine(image, matrix, (new_w, new_h), borderMode=cv2.BORDER_CONSTANT,
                          borderValue=(0, 0, 0))


@functools.lru_cache(maxsize=None)
def _detector():
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    return LandmarkDetector('hands', ('right_hand', 'left_hand'), static_image_mode=True)


@functools.lru_cache(maxsize=None)
def detect_path(path, angle_deg=0):
    """MediaPipe Hands on an image file, rotated first when ``angle_deg`` is not 0.

    Returns:
        perception.Detection (landmarks: dict side -> (21, 4) array or None).
    """
    image = cv2.imread(path)
    assert image is not None, 'cannot read %s' % path
    if angle_deg:
        image = rotate_padded(image, angle_deg)
    return _detector().process(image)


def detect(rel, angle_deg=0):
    """Like :func:`detect_path` for a file of ../shared/media (skips when absent)."""
    return detect_path(media.shared(rel), angle_deg)


def found_hands(detection):
    """The detected hands only: dict side -> array."""
    return {side: arr for side, arr in detection.landmarks.items() if arr is not None}


def rotate_landmarks(hand, angle_deg, width, height):
    """Real landmarks turned in the image plane about the wrist (pixel space), renormalised."""
    pts = np.asarray(hand, dtype=np.float64).copy()
    px = pts[:, :2] * [width, height]
    theta = math.radians(angle_deg)
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    px = (px - px[0]) @ rot.T + px[0]
    pts[:, :2] = px / [width, height]
    return pts


def turn_landmarks(hand, angle_deg, width, height):
    """Real landmarks turned about the image's vertical axis through the wrist, renormalised.

    The hand as a camera would see it after the person turned it ``angle_deg`` about
    the vertical (positive: the image's right side comes towards the camera), in the 3-D
    scale the rules use (x * width, y * height, z * width, as MediaPipe's z is in the
    scale of x), projected orthographically: x and z change, y stays.
    """
    pts = np.asarray(hand, dtype=np.float64).copy()
    scale = np.array([width, height, width], dtype=np.float64)
    p = pts[:, :3] * scale
    theta = math.radians(angle_deg)
    c, s = math.cos(theta), math.sin(theta)
    rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    p = (p - p[Hand.WRIST]) @ rot.T + p[Hand.WRIST]
    pts[:, :3] = p / scale
    return pts


@functools.lru_cache(maxsize=None)
def registry_video_hands(max_frames=30):
    """Holistic's hands in the first frames of the registry's Sports2D video (a fresh clone has it).

    Returns:
        tuple of (frame index, side, (21, 4) array, width, height).
    """
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    from sk_tracking.perception.source_registry import open_source
    out = []
    with open_source(media.registry('sports2d_demo.mp4')) as source, \
            LandmarkDetector('holistic', ('right_hand', 'left_hand', 'pose')) as detector:
        for frame in source:
            if frame.index >= max_frames:
                break
            detection = detector.process(frame.image)
            for side in ('right_hand', 'left_hand'):
                hand = detection.landmarks.get(side)
                if hand is not None:
                    out.append((frame.index, side, hand, detection.width, detection.height))
    return tuple(out)
