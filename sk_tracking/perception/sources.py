"""Frame sources: the protocol every source follows, and the camera, video and folder sources.

Sources are opened by name through the registry, :func:`sk_tracking.perception.source_registry.open_source`
(``camera:N``, ``performance:FILE``, a path...; ``topic:`` and ``bag:`` are registered by
``sk_tracking.ros.source_openers``). This module holds what they share:

- :class:`FrameSource`, the protocol: ``delivery`` (:data:`PULL`: ``read()`` returns the
  next :class:`Frame`, None at the end; :data:`PUSH`: frames arrive on their own thread,
  ``get(timeout_s)`` returns the newest, ``ended`` says the stream is over), ``live``
  (frames come on their own clock: the pipeline keeps only the newest), ``still_images``,
  ``recorded_clock`` (each frame's ``source_time_s`` is the ROS time it was recorded at:
  a bag), ``landmark_messages`` (frames carry recorded landmark messages, no image),
  ``fps``, ``frame_size`` ((width, height) after the crop; may be None when unknown)
  and ``description``;
- :class:`Pacer`, the one pacing helper: a frame at position t s of its source comes t s
  after the first (videos, performances, folders and bags in real time, the pipeline's
  rate cap);
- :class:`VideoCaptureSource` (a camera or a video file), :class:`ImageFolderSource`,
  :class:`LatestFrameGrabber` (a live pull source read on its own thread).

A source that does not open raises :class:`SourceError` naming it, at once: the node
turns that into a non-zero exit within seconds instead of waiting for frames.
"""

import collections
import os
import threading
import time

from sk_tracking.core import files

CAMERA_PREFIX = 'camera:'
IMAGE_EXTENSIONS = ('.jpg', '.jpeg', '.png', '.bmp', '.tif', '.tiff', '.webp')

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


def crop_region(full_shape, *rois):
    """The :class:`Region` of ``rois`` applied in turn to an image of ``full_shape`` (h, w, ...); None: no crop."""
    rois = [r for r in rois if r is not None]
    if not rois:
        return None
    return Region(sum(r[0] for r in rois), sum(r[1] for r in rois), full_shape[1], full_shape[0])


class SourceError(RuntimeError):
    """Raised when a source cannot be opened or fails while reading."""


def open_video_file(path, description=None):
    """An OpenCV capture of a video file that is a regular file (never a FIFO or a device).

    The file is opened here (refused by name when it is a FIFO, a device or a socket, see
    :func:`sk_tracking.core.files.open_regular`) and OpenCV reads it through that open
    descriptor (``/proc/self/fd/N``), so a file swapped for a FIFO after the check is
    still the checked file.

    Raises:
        SourceError: naming ``description`` (default: the path) when the file is missing
            or not a regular file. A capture that does not open is the caller's to check.
    """
    import cv2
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


def read_image(path, description=None):
    """A BGR image from a regular image file of at most ``files.MAX_IMAGE_BYTES``, or None
    when its bytes are not an image.

    Raises:
        SourceError: naming ``description`` (default: the path) when the file cannot be
            read: missing, a FIFO or a device, too large.
    """
    import cv2
    import numpy as np
    description = description or str(path)
    try:
        data = files.read_bytes(path, files.MAX_IMAGE_BYTES)
    except OSError as exc:
        raise SourceError('%s: %s' % (description, exc.strerror or exc)) from None
    if not data:
        return None
    return cv2.imdecode(np.frombuffer(data, dtype=np.uint8), cv2.IMREAD_COLOR)


def parse_roi(value):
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
    return tuple(parts)


def crop(image, roi):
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

    def __init__(self, enabled=True, max_lag_s=None, clock=time.monotonic, sleep=time.sleep):
        self.enabled = bool(enabled)
        self.max_lag_s = max_lag_s
        self._clock = clock
        self._sleep = sleep
        self._anchor = None

    def restart(self):
        """The next frame is the first of a new schedule (a loop starting again)."""
        self._anchor = None

    def wait(self, position_s):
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

    def __init__(self, roi=None):
        self.roi = parse_roi(roi)
        self.frames_read = 0

    def read(self):
        raise NotImplementedError

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __iter__(self):
        while True:
            frame = self.read()
            if frame is None:
                return
            yield frame

    def _frame(self, image, source_time_s, region=None):
        """A Frame of ``image`` cropped to the roi; ``region``: where ``image`` already lies in the picture."""
        if self.roi is not None:
            region = crop_region(image.shape, self.roi) if region is None else region._replace(
                x=region.x + self.roi[0], y=region.y + self.roi[1])
        frame = Frame(crop(image, self.roi), self.frames_read, time.time(), source_time_s, None, region)
        self.frames_read += 1
        return frame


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

    def __init__(self, spec, realtime=False, loop=False, roi=None, open_timeout_s=3.0):
        super().__init__(roi)
        import cv2
        self._cv2 = cv2
        self.is_camera = isinstance(spec, int) or str(spec).startswith('/dev/video')
        self.spec = spec
        self.description = ('camera %s' % spec) if self.is_camera else ('video %s' % spec)
        self.live = self.is_camera or bool(realtime)
        self.loop = bool(loop) and not self.is_camera
        if self.is_camera:
            self._cap = cv2.VideoCapture(spec)
        else:
            self._cap = open_video_file(spec, self.description)
        if not self._cap.isOpened():
            raise SourceError('%s could not be opened' % self.description)
        fps = self._cap.get(cv2.CAP_PROP_FPS)
        self.fps = fps if fps and fps > 0 and fps < 1000 else 30.0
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
    def frame_size(self):
        """(width, height) of the frames it delivers, after the crop."""
        image = crop(self._first_image, self.roi)
        return image.shape[1], image.shape[0]

    def read(self):
        if self._pending is not None:
            image, self._pending = self._pending, None
        else:
            ok, image = self._cap.read()
            if (not ok or image is None) and self.loop:
                self._cap.set(self._cv2.CAP_PROP_POS_FRAMES, 0)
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

    def close(self):
        if self._cap is not None:
            self._cap.release()
            self._cap = None


class ImageFolderSource(FrameSource):
    """The images of a folder in name order, or one image file.

    Args:
        path: folder or image file.
        loop: start again after the last image.
        rate_hz: images per second when paced (0 reads as fast as asked).
        roi: optional (x, y, w, h) crop.
    """

    still_images = True

    def __init__(self, path, loop=False, rate_hz=0.0, roi=None):
        super().__init__(roi)
        import cv2
        self._cv2 = cv2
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

    def read(self):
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
    def fps(self):
        return self.rate_hz if self.rate_hz > 0 else 30.0

    @property
    def frame_size(self):
        """(width, height) of the first image, after the crop."""
        image = read_image(self.paths[0], self.description)
        if image is None:
            raise SourceError('%s: %s is not a readable image' % (self.description, self.paths[0]))
        image = crop(image, self.roi)
        return image.shape[1], image.shape[0]


def is_camera_spec(spec):
    """True when ``spec`` names a camera (see :func:`open_source`), without opening anything."""
    if isinstance(spec, bool):
        return False
    text = str(spec).strip()
    return (text.startswith(CAMERA_PREFIX) or text.startswith('/dev/video')
            or (text.isdigit() and not os.path.isfile(text)))


class LatestFrameGrabber:
    """Reads a live source on its own thread and keeps only the newest frame.

    A consumer slower than the camera then always gets the freshest frame and never a
    backlog: latency stays flat however fast frames arrive. ``dropped`` counts frames
    replaced before anyone took them.

    Args:
        source: a :class:`FrameSource`.
    """

    def __init__(self, source):
        self.source = source
        self.dropped = 0
        self.error = None
        self._cond = threading.Condition()
        self._frame = None
        self._ended = False
        self._stop = False
        self._thread = threading.Thread(target=self._run, name='frame-grabber', daemon=True)
        self._thread.start()

    def _run(self):
        try:
            while not self._stop:
                frame = self.source.read()
                with self._cond:
                    if frame is None:
                        self._ended = True
                        self._cond.notify_all()
                        return
                    if self._frame is not None:
                        self.dropped += 1
                    self._frame = frame
                    self._cond.notify_all()
        except Exception as exc:  # handed to the consumer, which reports it with the source's name
            with self._cond:
                self.error = exc
                self._ended = True
                self._cond.notify_all()

    def get(self, timeout_s=1.0):
        """The newest frame not yet taken; None on timeout or at the end (see ``ended``)."""
        with self._cond:
            if self._frame is None and not self._ended:
                self._cond.wait(timeout_s)
            frame, self._frame = self._frame, None
            return frame

    @property
    def ended(self):
        with self._cond:
            return self._ended and self._frame is None

    def close(self):
        self._stop = True
        self._thread.join(timeout=2.0)
        self.source.close()
