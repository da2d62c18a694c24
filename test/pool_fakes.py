"""A stand-in detector for the worker-pool tests: no MediaPipe, behaviour read from the pixels.

Pixel (0, 0) of a frame says what the fake does: channel 0 = milliseconds to sleep,
channel 1 = 255 to end the worker's process (exit code DIE_CODE), 254 to raise, channel 2 =
the frame's id (echoed back). The result's 'pose' row is (id, frames this worker has seen,
worker pid, wall time when done), so a test sees which worker did which frame, that each
worker keeps its own state, and which finished first.
"""

import os
import time

import numpy as np

from sk_tracking.perception.landmark_detector import Detection

DIE_CODE = 7


class FakeDetector:
    def __init__(self, solution='fake'):
        self.solution = solution
        self.seen = 0
        self.closed = False

    def process(self, image):
        delay_ms, action, frame_id = (int(v) for v in image[0, 0, :3])
        if action == 255:
            os._exit(DIE_CODE)
        if action == 254:
            raise ValueError('fake failure on frame %d' % frame_id)
        time.sleep(delay_ms / 1000.0)
        self.seen += 1
        row = np.array([[frame_id, self.seen, os.getpid(), time.time()]], np.float64)
        return Detection({'pose': row}, image.shape[1], image.shape[0], delay_ms / 1000.0, None)

    def close(self):
        self.closed = True


def frame(frame_id, delay_ms=0, action=0, size=(16, 12)):
    """A small BGR image telling FakeDetector what to do."""
    image = np.zeros((size[1], size[0], 3), np.uint8)
    image[0, 0] = (delay_ms, action, frame_id)
    return image
