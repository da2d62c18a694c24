"""Pose landmarks from real pixels, for the training, feature and detector tests.

MediaPipe (pose solution, static image mode) runs on the labelled photos of
../shared/media/body (arms_up / arms_down / arms_out) and on frames of the registry
video sports2d_demo.mp4, whose people walk with their arms down. Results are cached for
the test session; MediaPipe runs once per image.
"""

import functools
import glob
import os

import cv2
import numpy as np

from sk_tracking.perception.landmarks import Pose
from sk_tracking.perception.layout import Layout

LAYOUT = Layout(('pose',))
CLASSES = ('arms_down', 'arms_out', 'arms_up')


@functools.lru_cache(maxsize=1)
def _detector():
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    return LandmarkDetector('pose', LAYOUT.parts, static_image_mode=True)


def pose_row(image_bgr):
    """The H_Key row of one image (pose layout), or None when nobody is found."""
    detection = _detector().process(image_bgr)
    if detection.landmarks['pose'] is None:
        return None
    return LAYOUT.pack(detection.landmarks)[0]


def photo_paths(media_dir):
    """(label, path) of every arms_* photo in ``media_dir``/body, sorted."""
    out = []
    for path in sorted(glob.glob(os.path.join(media_dir, 'body', 'arms_*'))):
        label = next(c for c in CLASSES if os.path.basename(path).startswith(c))
        out.append((label, path))
    return out


@functools.lru_cache(maxsize=4)
def photo_rows(media_dir):
    """(labels, rows, names) of the labelled photos; each photo must give a pose."""
    labels, rows, names = [], [], []
    for label, path in photo_paths(media_dir):
        row = pose_row(cv2.imread(path))
        assert row is not None, 'MediaPipe found no pose in %s' % path
        labels.append(label)
        rows.append(row)
        names.append(os.path.basename(path))
    return np.array(labels), np.array(rows), names


def arms_down(row):
    """True when both wrists hang below the elbows, which hang below the shoulders."""
    p = row.reshape(-1, 4)
    return all(p[wrist, 1] > p[elbow, 1] > p[shoulder, 1]
               for wrist, elbow, shoulder in ((Pose.LEFT_WRIST, Pose.LEFT_ELBOW, Pose.LEFT_SHOULDER),
                                              (Pose.RIGHT_WRIST, Pose.RIGHT_ELBOW, Pose.RIGHT_SHOULDER)))


@functools.lru_cache(maxsize=4)
def video_rows(video_path, step=6, max_rows=20):
    """Rows of every ``step``-th video frame whose person has both arms down."""
    cap = cv2.VideoCapture(video_path)
    rows, index = [], 0
    try:
        while len(rows) < max_rows:
            ok, image = cap.read()
            if not ok:
                break
            if index % step == 0:
                row = pose_row(image)
                if row is not None and arms_down(row):
                    rows.append(row)
            index += 1
    finally:
        cap.release()
    return np.array(rows)


def moved_person(image_bgr, scale, offset_frac):
    """The image with its content shrunk by ``scale`` and shifted by ``offset_frac``.

    The canvas keeps the original size and is filled with the image's mean colour, so
    the person stands elsewhere and appears further away; nothing else changes.
    """
    h, w = image_bgr.shape[:2]
    small = cv2.resize(image_bgr, (int(w * scale), int(h * scale)), interpolation=cv2.INTER_AREA)
    canvas = np.empty_like(image_bgr)
    canvas[:] = image_bgr.reshape(-1, 3).mean(axis=0).astype(np.uint8)
    x0, y0 = int(offset_frac[0] * w), int(offset_frac[1] * h)
    sh, sw = small.shape[:2]
    canvas[y0:y0 + sh, x0:x0 + sw] = small[:h - y0, :w - x0]
    return canvas


def dataset_rows(media_dir, video_path, n_copies, seed=0):
    """Photo and video rows with augmented copies, about as many rows per class.

    Every photo gets ``n_copies`` copies; the video rows (all arms_down) get fewer, so
    that arms_down holds about as many rows as each other class.

    Returns:
        (X, y, groups): groups name the photo or video each row came from.
    """
    from sk_tracking.learning.pose_augmentation import augment
    rng = np.random.default_rng(seed)
    labels, rows, names = photo_rows(media_dir)
    video = video_rows(video_path)
    X = [rows, video]
    y = [labels, np.array(['arms_down'] * len(video))]
    groups = [np.array(names), np.array(['video'] * len(video))]
    video_copies = max(1, n_copies * 2 // max(len(video), 1) - 1)
    for source_rows, source_labels, source_groups, copies in (
            (rows, labels, names, n_copies),
            (video, ['arms_down'] * len(video), ['video'] * len(video), video_copies)):
        X.append(augment(source_rows, LAYOUT, copies, rng))
        y.append(np.repeat(source_labels, copies))
        groups.append(np.repeat(source_groups, copies))
    return np.vstack(X), np.concatenate(y), np.concatenate(groups)
