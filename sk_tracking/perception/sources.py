"""Frame sources: the protocol every source follows and what every source shares.

Sources are opened by name through the registry, :func:`sk_tracking.perception.source_registry.open_source`
(``camera:N``, ``performance:FILE``, a path...; ``topic:`` and ``bag:`` are registered by
``sk_tracking.ros.source_openers``). Each kind is a module of its own (cameras and videos:
:mod:`sk_tracking.perception.video_source`, image folders:
:mod:`sk_tracking.perception.image_folder_source`, performances:
:mod:`sk_tracking.perception.performance`, image topics and bags under ``sk_tracking.ros``);
this module holds what they share:

- :class:`FrameSource`, the protocol: ``delivery`` (:data:`PULL`: ``read()`` returns the
  next :class:`Frame`, None at the end; :data:`PUSH`: frames arrive on their own thread,
  ``get(timeout_s)`` returns the newest, ``ended`` says the stream is over), ``live``
  (frames come on their own clock: the pipeline keeps only the newest), ``still_images``,
  ``recorded_clock`` (each frame's ``source_time_s`` is the ROS time it was recorded at:
  a bag), ``landmark_messages`` (frames carry recorded landmark messages, no image),
  ``fps``, ``frame_size`` ((width, height) after the crop; may be None when unknown)
  and ``description``. Every source subclasses it, so a caller reads these attributes
  and never asks which kind of source it holds;
- :class:`Frame` and :class:`Region` (where a crop lies in the full picture), the crop
  (:func:`parse_roi`, :func:`crop`, :func:`crop_region`);
- :class:`Pacer`, the one pacing helper: a frame at position t s of its source comes t s
  after the first (videos, performances, folders and bags in real time, the pipeline's
  rate cap).

A source that does not open raises :class:`SourceError` naming it, at once: the node
turns that into a non-zero exit within seconds instead of waiting for frames.
"""

import collections
import time
from typing import Any, Callable, Iterator, Optional, Tuple

import numpy as np

from sk_tracking.core.errors import RuntimeFailure

Roi = Tuple[int, int, int, int]

Frame = collections.namedtuple('Frame', ['image', 'index', 'stamp_s', 'source_time_s', 'frame_id', 'region',
                                       'message'],
                               defaults=(None, None, None))
Frame.__doc__ = """One frame from a source.

Attributes:
    image: BGR uint8 array (h, w, 3), cropped to the region of interest if one is set.
    index: 0-based frame number within the source.
    stamp_s: wall-clock time (time.time()) at which the frame was captured or read.
    source_time_s: position in the source in seconds (video time; index / fps otherwise).
    frame_id: the camera frame the image came with (an image topic's header.frame_id), or
        None when the source has none (cameras, files: the node's ``frame_id`` parameter).
    region: where ``image`` lies in the source's full picture, a :class:`Region` (the crop's
        offset and the uncropped size, for the camera model of the crop), or None when
        ``image`` is the full picture.
    message: a recorded landmark message the frame is (a bag of Holistic messages:
        ``image`` is None then and nothing is detected), else None.
"""

#: How a source hands out frames (:attr:`FrameSource.delivery`).
PULL = 'pull'
PUSH = 'push'

Region = collections.namedtuple('Region', ['x', 'y', 'full_width', 'full_height'])
Region.__doc__ = """A crop's top-left pixel (x, y) in the full picture of full_width x full_height."""


def crop_region(full_shape: Tuple[int, ...], *rois: Optional[Roi]) -> Optional[Region]:
    """The :class:`Region` of ``rois`` applied in turn to an image of ``full_shape`` (h, w, ...); None: no crop."""
    given = [r for r in rois if r is not None]
    if not given:
        return None
    return Region(sum(r[0] for r in given), sum(r[1] for r in given), full_shape[1], full_shape[0])


class SourceError(RuntimeFailure):
    """Raised when a source cannot be opened or fails while reading."""


def parse_roi(value: Any) -> Optional[Roi]:
    """Parses a region of interest "x,y,w,h" (pixels) into a tuple, or None for "".

    Raises:
        SourceError: if it is not four non-negative integers with w, h > 0.
    """
    if value is None or value == '' or value == []:
        return None
    try:
        if isinstance(value, str):
            parts = [int(v) for v in value.replace(' ', '').split(',')]
        else:
            parts = [int(v) for v in value]
    except (TypeError, ValueError):
        raise SourceError('roi must be "x,y,w,h" in pixels, got %r' % (value,)) from None
    if len(parts) != 4 or min(parts) < 0 or parts[2] == 0 or parts[3] == 0:
        raise SourceError('roi must be "x,y,w,h" with w, h > 0, got %r' % (value,))
    return (parts[0], parts[1], parts[2], parts[3])


def crop(image: np.ndarray, roi: Optional[Roi]) -> np.ndarray:
    """Crops ``image`` to ``roi`` (x, y, w, h), clipped to the image.

    Raises:
        SourceError: if the region lies entirely outside the image.
    """
    if roi is None:
        return image
    x, y, w, h = roi
    height, width = image.shape[:2]
    if x >= width or y >= height:
        raise SourceError('roi %s lies outside the %dx%d image' % (roi, width, height))
    return image[y:min(y + h, height), x:min(x + w, width)]


class Pacer:
    """Paces frames at their position in the source, on the wall clock (monotonic).

    The frame at position ``t`` s comes ``t`` s after the first one. Falling more than
    ``max_lag_s`` behind (None: never) starts the schedule again from the late frame,
    so a stall gives no burst of catch-up frames.

    Args:
        enabled: False: :meth:`wait` never sleeps.
        max_lag_s: see above.
        clock, sleep: the wall clock and its sleep (tests pass fakes).
    """

    def __init__(self, enabled: bool = True, max_lag_s: Optional[float] = None,
                 clock: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep):
        self.enabled = bool(enabled)
        self.max_lag_s = max_lag_s
        self._clock = clock
        self._sleep = sleep
        self._anchor: Optional[float] = None

    def restart(self) -> None:
        """The next frame is the first of a new schedule (a loop starting again)."""
        self._anchor = None

    def wait(self, position_s: float) -> float:
        """Sleeps until the frame at ``position_s`` is due; returns the seconds slept."""
        if not self.enabled:
            return 0.0
        now = self._clock()
        if self._anchor is None or (self.max_lag_s is not None
                                    and now - (self._anchor + position_s) > self.max_lag_s):
            self._anchor = now - position_s
        delay = self._anchor + position_s - now
        if delay > 0:
            self._sleep(delay)
            return delay
        return 0.0


class FrameSource:
    """Base class: ``read()`` returns the next :class:`Frame`, or None at the end."""

    description = 'source'
    #: PULL: ``read()`` gives the next frame; PUSH: ``get(timeout_s)`` the newest, ``ended``.
    delivery = PULL
    #: True for sources whose frames arrive on their own clock (cameras, paced video).
    live = False
    #: True for unrelated still images (MediaPipe's static image mode, no tracking).
    still_images = False
    #: True when ``source_time_s`` is the ROS time the frame was recorded at (a bag): a
    #: replay in video time stamps the frame with it instead of counting frames.
    recorded_clock = False
    #: True when frames carry recorded landmark messages (``Frame.message``), no image.
    landmark_messages = False

    #: A PUSH source's stream is over (a PULL source ends with ``read()`` returning None).
    ended = False
    #: Frames replaced by newer ones before anyone took them (a PUSH source keeps only the newest).
    dropped = 0
    #: Inputs the source refused (an image topic's unusable images): an EventRate, with
    #: ``last_rejection`` saying why; None for a source that refuses nothing.
    rejections = None
    #: Frames per second at the source's own rate, or None for one on its own clock (an image topic).
    fps: Optional[float] = None
    #: (width, height) of the frames after the crop, or None when unknown.
    frame_size: Optional[Tuple[int, int]] = None

    def __init__(self, roi: Any = None):
        self.roi = parse_roi(roi)
        self.frames_read = 0

    def read(self) -> Optional[Frame]:
        """The next frame (a PULL source), None at the end."""
        raise NotImplementedError

    def close(self) -> None:
        """Releases what the source holds (a capture, a subscription, a bag)."""

    def __enter__(self) -> 'FrameSource':
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __iter__(self) -> Iterator[Frame]:
        while True:
            frame = self.read()
            if frame is None:
                return
            yield frame

    def _frame(self, image: np.ndarray, source_time_s: float, region: Optional[Region] = None) -> Frame:
        """A Frame of ``image`` cropped to the roi; ``region``: where ``image`` already lies in the picture."""
        if self.roi is not None:
            region = crop_region(image.shape, self.roi) if region is None else region._replace(
                x=region.x + self.roi[0], y=region.y + self.roi[1])
        frame = Frame(crop(image, self.roi), self.frames_read, time.time(), source_time_s, None, region)
        self.frames_read += 1
        return frame
