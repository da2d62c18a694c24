"""A folder of images in name order, or one image file, as a frame source.

:func:`read_image` is the one way an image file is read (a regular file of at most
``files.MAX_IMAGE_BYTES``); :class:`ImageFolderSource` follows the
:class:`sk_tracking.perception.sources.FrameSource` protocol (unrelated still images,
paced at ``rate_hz`` when given).
"""

import os
from typing import Any, Optional, Tuple

import cv2
import numpy as np

from sk_tracking.core import files
from sk_tracking.perception.sources import Frame, FrameSource, Pacer, SourceError, crop

IMAGE_EXTENSIONS = ('.jpg', '.jpeg', '.png', '.bmp', '.tif', '.tiff', '.webp')


def read_image(path: Any, description: Optional[str] = None) -> Optional[np.ndarray]:
    """A BGR image from a regular image file of at most ``files.MAX_IMAGE_BYTES``, or None
    when its bytes are not an image.

    Raises:
        SourceError: naming ``description`` (default: the path) when the file cannot be
            read: missing, a FIFO or a device, too large.
    """
    description = description or str(path)
    try:
        data = files.read_bytes(path, files.MAX_IMAGE_BYTES)
    except OSError as exc:
        raise SourceError('%s: %s' % (description, exc.strerror or exc)) from None
    if not data:
        return None
    return cv2.imdecode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_COLOR)


class ImageFolderSource(FrameSource):
    """The images of a folder in name order, or one image file.

    Args:
        path: folder or image file.
        loop: start again after the last image.
        rate_hz: images per second when paced (0 reads as fast as asked).
        roi: optional (x, y, w, h) crop.
    """

    still_images = True

    def __init__(self, path: str, loop: bool = False, rate_hz: float = 0.0, roi: Any = None):
        super().__init__(roi)
        self.description = 'images %s' % path
        if os.path.isdir(path):
            self.paths = sorted(os.path.join(path, f) for f in os.listdir(path)
                                if f.lower().endswith(IMAGE_EXTENSIONS))
            if not self.paths:
                raise SourceError('%s: the folder holds no images (%s)'
                                  % (self.description, ' '.join(IMAGE_EXTENSIONS)))
        elif os.path.exists(path):
            self.paths = [path]
        else:
            raise SourceError('%s: no such file or folder' % self.description)
        # A FIFO or a device among the images would block or never end: refused by name
        # now, not when its turn comes (each is checked again when it is read).
        for image_path in self.paths:
            try:
                files.check_regular(image_path, os.stat(image_path), files.MAX_IMAGE_BYTES)
            except OSError as exc:
                raise SourceError('%s: %s %s' % (self.description, image_path, exc.strerror or exc)) from None
        self.loop = bool(loop)
        self.rate_hz = float(rate_hz)
        self.live = self.rate_hz > 0
        self._next = 0
        # A late image restarts the schedule: no burst of catch-up images.
        self._pacer = Pacer(self.rate_hz > 0, max_lag_s=1.0 / self.rate_hz if self.rate_hz > 0 else None)

    def read(self) -> Optional[Frame]:
        if self._next >= len(self.paths):
            if not self.loop:
                return None
            self._next = 0
        path = self.paths[self._next]
        self._next += 1
        image = read_image(path, self.description)
        if image is None:
            raise SourceError('%s: %s is not a readable image' % (self.description, path))
        self._pacer.wait(self.frames_read / self.fps)
        return self._frame(image, self.frames_read / self.fps)

    @property
    def fps(self) -> float:  # type: ignore[override]
        return self.rate_hz if self.rate_hz > 0 else 30.0

    @property
    def frame_size(self) -> Tuple[int, int]:  # type: ignore[override]
        """(width, height) of the first image, after the crop."""
        image = read_image(self.paths[0], self.description)
        if image is None:
            raise SourceError('%s: %s is not a readable image' % (self.description, self.paths[0]))
        image = crop(image, self.roi)
        return image.shape[1], image.shape[0]
