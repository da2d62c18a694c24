"""Frames for the benchmarks: real video, resized to the benchmark's frame size."""

import os

from sk_tracking.core.errors import RuntimeFailure

#: The frame size every throughput and latency figure is measured on.
FRAME_SIZE = (640, 480)


class BenchMediaError(RuntimeFailure):
    """Raised when a benchmark video is missing or gives too few frames."""


def load_frames(path, n_frames, size=FRAME_SIZE, start_frame=0):
    """``n_frames`` frames of a video from ``start_frame`` on, resized to ``size`` (width, height), BGR.

    Raises:
        BenchMediaError: when the file is missing or holds no frame.
    """
    import cv2
    if not os.path.isfile(path):
        raise BenchMediaError('%s: no such video' % path)
    cap = cv2.VideoCapture(path)
    frames = []
    skipped = 0
    try:
        while len(frames) < n_frames:
            ok, image = cap.read()
            if not ok or image is None:
                break
            if skipped < start_frame:
                skipped += 1
                continue
            frames.append(cv2.resize(image, size, interpolation=cv2.INTER_AREA))
    finally:
        cap.release()
    if not frames:
        raise BenchMediaError('%s: no frame could be read' % path)
    return frames


def write_video(path, frames, fps=30.0):
    """Writes frames to an MP4 (mp4v) file that the publisher's video source reads.

    Returns:
        the path.
    """
    import cv2
    height, width = frames[0].shape[:2]
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*'mp4v'), fps, (width, height))
    try:
        for image in frames:
            writer.write(image)
    finally:
        writer.release()
    return path
