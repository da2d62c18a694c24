"""Cameras and video files, read with OpenCV: one source for both (a camera is a capture on its own clock).

:func:`open_video_file` is the one way a video file is opened (a regular file only, never
a FIFO or a device); :class:`VideoCaptureSource` follows the
:class:`sk_tracking.perception.sources.FrameSource` protocol.
"""

import os
import time
from typing import Any, Optional, Tuple, Union

import cv2

from sk_tracking.core import files
from sk_tracking.perception.sources import Frame, FrameSource, Pacer, SourceError, crop


def open_video_file(path: Any, description: Optional[str] = None) -> cv2.VideoCapture:
    """An OpenCV capture of a video file that is a regular file (never a FIFO or a device).

    The file is opened here (refused by name when it is a FIFO, a device or a socket, see
    :func:`sk_tracking.core.files.open_regular`) and OpenCV reads it through that open
    descriptor (``/proc/self/fd/N``), so a file swapped for a FIFO after the check is
    still the checked file.

    Raises:
        SourceError: naming ``description`` (default: the path) when the file is missing
            or not a regular file. A capture that does not open is the caller's to check.
    """
    description = description or str(path)
    try:
        handle = files.open_regular(path)
    except FileNotFoundError:
        raise SourceError('%s: no such file' % description) from None
    except OSError as exc:
        raise SourceError('%s: %s' % (description, exc.strerror or exc)) from None
    with handle:
        proc_path = '/proc/self/fd/%d' % handle.fileno()
        # OpenCV opens the path itself; /proc/self/fd/N is the very file opened above.
        return cv2.VideoCapture(proc_path if os.path.exists(proc_path) else str(path))


class VideoCaptureSource(FrameSource):
    """A camera (index or device path) or a video file, read with OpenCV.

    Args:
        spec: camera index (int) or path.
        realtime: for files, pace frames at the video's own frame rate; cameras are
            always real time.
        loop: for files, start again at the end instead of ending.
        roi: optional (x, y, w, h) crop.
        open_timeout_s: how long a camera may take to deliver its first frame.
    """

    def __init__(self, spec: Union[int, str], realtime: bool = False, loop: bool = False, roi: Any = None,
                 open_timeout_s: float = 3.0):
        super().__init__(roi)
        self.is_camera = isinstance(spec, int) or str(spec).startswith('/dev/video')
        self.spec = spec
        self.description = ('camera %s' % spec) if self.is_camera else ('video %s' % spec)
        self.live = self.is_camera or bool(realtime)
        self.loop = bool(loop) and not self.is_camera
        if self.is_camera:
            self._cap: Optional[cv2.VideoCapture] = cv2.VideoCapture(spec)
        else:
            self._cap = open_video_file(spec, self.description)
        if not self._cap.isOpened():
            raise SourceError('%s could not be opened' % self.description)
        fps = self._cap.get(cv2.CAP_PROP_FPS)
        self.fps: float = fps if fps and fps > 0 and fps < 1000 else 30.0
        self._pacer = Pacer(bool(realtime) and not self.is_camera)
        self._loop_start = 0
        self._pending = None
        # Read the first frame now so that a camera that opens but delivers nothing,
        # or a file that is not a video, fails here with its name.
        deadline = time.monotonic() + open_timeout_s
        while True:
            ok, image = self._cap.read()
            if ok and image is not None:
                self._pending = self._first_image = image
                break
            if not self.is_camera or time.monotonic() > deadline:
                self._cap.release()
                raise SourceError('%s delivered no frame' % self.description)
            time.sleep(0.05)

    @property
    def frame_size(self) -> Tuple[int, int]:  # type: ignore[override]
        """(width, height) of the frames it delivers, after the crop."""
        image = crop(self._first_image, self.roi)
        return image.shape[1], image.shape[0]

    def read(self) -> Optional[Frame]:
        if self._pending is not None:
            image, self._pending = self._pending, None
        elif self._cap is None:
            return None  # closed
        else:
            ok, image = self._cap.read()
            if (not ok or image is None) and self.loop:
                self._cap.set(cv2.CAP_PROP_POS_FRAMES, 0)
                self._pacer.restart()
                self._loop_start = self.frames_read
                ok, image = self._cap.read()
            if not ok or image is None:
                return None
        # Position in the source from the frame count: container timestamps differ
        # between OpenCV back-ends, the count does not.
        source_time = (self.frames_read - self._loop_start) / self.fps
        self._pacer.wait(source_time)
        return self._frame(image, source_time)

    def close(self) -> None:
        if self._cap is not None:
            self._cap.release()
            self._cap = None
