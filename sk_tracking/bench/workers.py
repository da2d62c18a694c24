"""What handing frames to worker processes costs: a frame's round trip through a DetectorPool.

:class:`EchoDetector` answers at once, so the round trip of a 640x480 frame less that of a
tiny one is what pickling the image through the pipe costs (``make bench``, section workers).
"""

import statistics
import time

import numpy as np

from sk_tracking.perception.landmark_detector import Detection
from sk_tracking.perception.worker_pool import DetectorPool


class EchoDetector:
    """A detector that finds nobody at once (runs inside a worker)."""

    def process(self, image):
        return Detection({}, image.shape[1], image.shape[0], 0.0, None)

    def close(self):
        pass


def transfer_ms(size=(640, 480), repeats=200):
    """Median round-trip ms of a ``size`` frame and of a 2x2 frame through a one-worker pool.

    Returns:
        dict: frame_ms, tiny_ms, transfer_ms (their difference: the image's pickling both
        ways of the pipe, one way really: results are small), frame_bytes, send_ms (median
        time of the parent's send of the frame).
    """
    width, height = size
    frame = np.random.default_rng(0).integers(0, 255, (height, width, 3), dtype=np.uint8)
    tiny = np.zeros((2, 2, 3), np.uint8)
    with DetectorPool(EchoDetector, {}, workers=1) as pool:
        times = {}
        for name, image in (('tiny', tiny), ('frame', frame), ('tiny', tiny), ('frame', frame)):
            samples = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                pool.submit(image)
                pool.take()
                samples.append((time.perf_counter() - t0) * 1e3)
            times.setdefault(name, []).extend(samples)
        send_ms = statistics.median(pool.transfer_s) * 1e3
    frame_ms, tiny_ms = statistics.median(times['frame']), statistics.median(times['tiny'])
    return {'frame_ms': frame_ms, 'tiny_ms': tiny_ms, 'transfer_ms': frame_ms - tiny_ms,
            'frame_bytes': int(frame.nbytes), 'send_ms': send_ms}
