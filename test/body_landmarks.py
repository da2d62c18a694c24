"""Pose landmarks of the shared and registry media, computed once per pytest session.

Every body-pose test file asks here, so MediaPipe runs over each photo and video only
once however many files use it.
"""

import functools

import cv2

from sk_tracking.perception.landmark_detector import LandmarkDetector
from sk_tracking.perception.source_registry import open_source


@functools.lru_cache(maxsize=None)
def photo(path, rotate=None):
    """(pose array or None, width, height) of one photo, optionally rotated (a cv2.ROTATE_* code)."""
    image = cv2.imread(path)
    assert image is not None, 'cannot read %s' % path
    if rotate is not None:
        image = cv2.rotate(image, rotate)
    with LandmarkDetector('pose', ('pose',), static_image_mode=True) as detector:
        det = detector.process(image)
    return det.landmarks['pose'], det.width, det.height


@functools.lru_cache(maxsize=None)
def video(path):
    """List of (pose array or None, width, height), one per frame, tracked as a stream."""
    frames = []
    with LandmarkDetector('pose', ('pose',), static_image_mode=False) as detector, open_source(path) as source:
        for frame in source:
            det = detector.process(frame.image)
            frames.append((det.landmarks['pose'], det.width, det.height))
    return frames
