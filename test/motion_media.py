"""Real hand landmarks for the motion tests, found by MediaPipe once per test process.

- :func:`asl_frames`: MediaPipe Hands (video mode) on every frame of the shared
  ``video/asl_hand_13s__tfjs.mp4`` (25 fps, one real hand making signs in place: the
  wrist moves under one palm length in all). Skips when ../shared/media is absent.
- :func:`registry_hands`: the hands MediaPipe Holistic finds in the first frames of the
  registry video ``sports2d_demo.mp4`` (present after ``make setup``, so a fresh clone
  has them). Those hands are small (palm about 0.015 of the image width); they are
  scaled about the wrist to a palm of 0.08, as a hand near the camera.
"""

import functools

import cv2
import media
import numpy as np

from sk_tracking.motion import palm_length
from sk_tracking.perception.landmarks import Hand

ASL_VIDEO = 'video/asl_hand_13s__tfjs.mp4'
ASL_FPS = 25.0


def _video_hands(path, solution, max_frames):
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    capture = cv2.VideoCapture(path)
    hands = []
    with LandmarkDetector(solution, ('right_hand', 'left_hand')) as detector:
        for _ in range(max_frames):
            ok, image = capture.read()
            if not ok:
                break
            found = detector.process(image).landmarks
            hands.append(next((found[s] for s in ('right_hand', 'left_hand') if found.get(s) is not None), None))
    capture.release()
    return hands


@functools.lru_cache(maxsize=None)
def asl_frames():
    """(n, 21, 4) real landmarks of the ASL video's hand, one per frame (frames without a hand left out)."""
    hands = _video_hands(media.shared(ASL_VIDEO), 'hands', 400)
    return np.asarray([h for h in hands if h is not None])


def scaled(hand, palm=0.08):
    """``hand`` scaled about its wrist to the given palm length (normalised image units)."""
    out = np.array(hand, dtype=np.float64, copy=True)
    wrist = out[Hand.WRIST, :2].copy()
    out[:, :2] = (out[:, :2] - wrist) * (palm / palm_length(out)) + wrist
    return out


@functools.lru_cache(maxsize=None)
def registry_hands(max_frames=90):
    """Real hands (scaled to palm 0.08) that Holistic finds in the registry video's first frames."""
    hands = _video_hands(media.registry('sports2d_demo.mp4'), 'holistic', max_frames)
    found = [scaled(h) for h in hands if h is not None and palm_length(h) > 0.008]
    assert len(found) >= 6, 'MediaPipe found only %d hands in sports2d_demo.mp4' % len(found)
    return np.asarray(found)
