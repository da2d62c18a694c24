"""A performance: spans of a video's real frames, played in order as one new video.

The demo video shows each jumping-jack pose for 0.1-1 s, too short to drive a base far.
A performance file lists spans of the video's own frames and how long to play each,
so that the demo shows "arms up for 3 s, arms out for 1 s, ..." with nothing but the
video's pixels. A YAML file (``config/demo_performance.yaml``)::

    video: ../.cache/media/sports2d_demo.mp4  # relative to this file; ~ and $VARS expanded
    roi: [350, 0, 650, 500]                   # crop (x, y, w, h) of every frame, optional
    segments:
      - name: arms up         # free text for the summary
        class: UP             # what the frames show ("" for nobody): the planned action
        from_s: 0.583         # the span of the video, in its own seconds
        to_s: 1.000
        play_s: 3.0           # how long the segment lasts in the performance
        mode: pingpong        # pingpong: forth and back over the span; hold: its first frame
        roi: [1100, 0, 650, 500]   # optional, this segment only

:func:`load_performance` reads and validates it (:class:`PerformanceError` names the
file and the segment); :class:`PerformanceSource` plays it like a video at the video's
frame rate (``source: performance:PATH``). Where the base should go if every segment
drove its class's action is robot control's to say
(:func:`sk_tracking.control.planned_path.plan_path`). Plain Python: no ROS.
"""

import collections
import math
import os
from typing import Any, Dict, List, Optional, Set, Tuple

from sk_tracking.core.config_files import load_yaml
from sk_tracking.perception.sources import Frame, FrameSource, Pacer, SourceError, crop, crop_region, parse_roi
from sk_tracking.perception.video_source import open_video_file

MODES = ('pingpong', 'hold')
SEGMENT_KEYS = {'name', 'class', 'from_s', 'to_s', 'play_s', 'mode', 'roi'}
TOP_KEYS = {'video', 'roi', 'segments'}
MAX_PLAY_S = 600.0  # one segment; a longer one is a typo, not a demo
#: Most segments a performance may have, and its longest total play time, s: the frame
#: plan is built at opening (a list entry per frame), so without them 20,000 segments of
#: 600 s each (every one within its bounds) would take hours and gigabytes before the
#: first frame.
MAX_SEGMENTS = 1000
MAX_TOTAL_S = 3600.0

Segment = collections.namedtuple('Segment', [
    'name', 'label', 'from_s', 'to_s', 'play_s', 'mode', 'roi', 'start_s', 'n_frames', 'video_frames'])
Segment.__doc__ = """One validated segment of a performance.

Attributes:
    name: its text for the summary.
    label: the class its frames show ("" for nobody in view).
    from_s, to_s: the span of the video, in the video's seconds.
    play_s: requested duration in the performance, s.
    mode: 'pingpong' or 'hold'.
    roi: (x, y, w, h) crop of its frames, or None.
    start_s: when it starts in the performance, s (the sum of the earlier segments' frames / fps).
    n_frames: how many frames it plays.
    video_frames: the video frame indices it plays, in order (len n_frames).
"""


class PerformanceError(SourceError):
    """A performance file cannot be read or is invalid; the message names the file and the segment."""


class Performance:
    """A validated performance (see the module docstring).

    Attributes:
        path: the YAML file.
        video: the video's absolute path.
        fps: the video's frame rate; the performance plays at it.
        segments: the :class:`Segment` list.
    """

    def __init__(self, path: str, video: str, fps: float, segments: List[Any]) -> None:
        self.path = path
        self.video = video
        self.fps = fps
        self.segments = segments

    @property
    def n_frames(self) -> int:
        """Frames the performance plays, every segment's together."""
        return sum(s.n_frames for s in self.segments)

    @property
    def duration_s(self) -> float:
        """Seconds the performance lasts at the video's frame rate."""
        return self.n_frames / self.fps

    def frame_plan(self) -> List[Tuple[int, Any]]:
        """[(video frame index, roi)] for every frame of the performance, in order."""
        return [(index, s.roi) for s in self.segments for index in s.video_frames]

    def describe(self) -> List[str]:
        """One line per segment: what it plays and for how long."""
        return ['%-16s %-5s video %.2f-%.2f s %-8s %5.2f s (%d frames)'
                % (s.name, s.label or '-', s.from_s, s.to_s, s.mode, s.n_frames / self.fps, s.n_frames)
                for s in self.segments]


def _video_info(path: str) -> Tuple[float, int, int, int]:
    import cv2
    try:
        cap = open_video_file(path, 'video %s' % path)
    except SourceError as exc:
        raise PerformanceError(str(exc)) from None
    try:
        if not cap.isOpened():
            raise PerformanceError('video %s could not be opened' % path)
        fps = cap.get(cv2.CAP_PROP_FPS)
        count = int(cap.get(cv2.CAP_PROP_FRAME_COUNT))
        width, height = int(cap.get(cv2.CAP_PROP_FRAME_WIDTH)), int(cap.get(cv2.CAP_PROP_FRAME_HEIGHT))
    finally:
        cap.release()
    if not (fps and 0 < fps < 1000):
        raise PerformanceError('video %s reports no usable frame rate (%r)' % (path, fps))
    if count <= 0:
        raise PerformanceError('video %s reports no frames' % path)
    return fps, count, width, height


def _number(where: str, key: str, value: Any, minimum: float, maximum: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise PerformanceError('%s: %s must be a number, got %r' % (where, key, value))
    if not minimum <= value <= maximum:
        raise PerformanceError('%s: %s must be in [%g, %g], got %g' % (where, key, minimum, maximum, value))
    return float(value)


def _roi(where: str, value: Any, width: int, height: int) -> Any:
    try:
        roi = parse_roi(value)
    except SourceError as exc:
        raise PerformanceError('%s: %s' % (where, exc)) from None
    if roi is not None and (roi[0] >= width or roi[1] >= height):
        raise PerformanceError('%s: roi %s lies outside the %dx%d video' % (where, list(roi), width, height))
    return roi


def _video_frames(mode: str, first: int, last: int, n_frames: int) -> List[int]:
    if mode == 'hold' or first == last:
        return [first] * n_frames
    cycle = list(range(first, last + 1)) + list(range(last - 1, first, -1))
    return [cycle[i % len(cycle)] for i in range(n_frames)]


def load_performance(path: Any) -> Performance:
    """Reads and validates a performance file.

    Raises:
        PerformanceError: naming the file (and the segment) when it cannot be read, is not
            valid YAML, has unknown keys, a span outside the video, a bad mode, duration or
            roi, or the video does not open.
    """
    path = os.path.abspath(os.path.expanduser(str(path)))
    data = load_yaml(path, PerformanceError, 'the performance')
    if not isinstance(data, dict):
        raise PerformanceError('%s: expected a dict with video and segments, got %r' % (path, type(data).__name__))
    unknown = set(data) - TOP_KEYS
    if unknown:
        raise PerformanceError('%s: unknown keys %s (known: %s)' % (path, sorted(unknown), sorted(TOP_KEYS)))
    video = data.get('video')
    if not isinstance(video, str) or not video.strip():
        raise PerformanceError('%s: video must name a video file' % path)
    video = os.path.expanduser(os.path.expandvars(video.strip()))
    video = os.path.normpath(os.path.join(os.path.dirname(path), video))
    if not os.path.exists(video):
        raise PerformanceError('%s: video %s: no such file' % (path, video))
    entries = data.get('segments')
    if not isinstance(entries, list) or not entries:
        raise PerformanceError('%s: segments must be a non-empty list' % path)
    if len(entries) > MAX_SEGMENTS:
        raise PerformanceError('%s: %d segments, more than the %d a performance may have'
                               % (path, len(entries), MAX_SEGMENTS))
    fps, count, width, height = _video_info(video)
    default_roi = _roi(path, data.get('roi'), width, height)
    segments = []
    start_frames = 0
    for number, entry in enumerate(entries, 1):
        where = '%s: segment %d' % (path, number)
        if not isinstance(entry, dict):
            raise PerformanceError('%s: expected a dict, got %r' % (where, entry))
        name = str(entry.get('name', 'segment %d' % number))
        where = '%s (%s)' % (where, name)
        unknown = set(entry) - SEGMENT_KEYS
        if unknown:
            raise PerformanceError('%s: unknown keys %s (known: %s)' % (where, sorted(unknown), sorted(SEGMENT_KEYS)))
        missing = [k for k in ('from_s', 'play_s') if k not in entry]
        if missing:
            raise PerformanceError('%s: missing %s' % (where, ', '.join(missing)))
        label = entry.get('class', '')
        label = '' if label is None else str(label)
        video_s = count / fps
        from_s = _number(where, 'from_s', entry['from_s'], 0.0, video_s)
        to_s = _number(where, 'to_s', entry.get('to_s', entry['from_s']), from_s, video_s)
        play_s = _number(where, 'play_s', entry['play_s'], 1.0 / fps, MAX_PLAY_S)
        mode = entry.get('mode', 'pingpong')
        if mode not in MODES:
            raise PerformanceError('%s: mode must be one of %s, got %r' % (where, ', '.join(MODES), mode))
        roi = _roi(where, entry['roi'], width, height) if 'roi' in entry else default_roi
        first = min(count - 1, int(math.ceil(from_s * fps - 1e-6)))
        last = max(first, min(count - 1, int(math.floor(to_s * fps + 1e-6))))
        n_frames = max(1, int(round(play_s * fps)))
        if (start_frames + n_frames) / fps > MAX_TOTAL_S:
            raise PerformanceError('%s: the performance would last more than %g s (the longest allowed)'
                                   % (where, MAX_TOTAL_S))
        segments.append(Segment(name, label, from_s, to_s, play_s, mode, roi, start_frames / fps,
                                n_frames, _video_frames(mode, first, last, n_frames)))
        start_frames += n_frames
    return Performance(path, video, fps, segments)


class PerformanceSource(FrameSource):
    """Plays a performance like a video at the video's frame rate.

    The video is read once at opening; only the frames the performance uses are kept
    (cropped), so a long performance of a short span costs the span's memory.

    Args:
        path: the performance YAML.
        realtime: pace frames at the video's frame rate (else as fast as they are asked for).
        loop: start again after the last segment.
        roi: optional crop applied after each segment's own roi.

    Raises:
        PerformanceError: the file is invalid or the video does not deliver a frame it names.
    """

    def __init__(self, path: Any, realtime: bool = False, loop: bool = False, roi: Any = None) -> None:
        super().__init__(roi)
        self.performance = load_performance(path)
        self.description = 'performance %s' % self.performance.path
        self.fps: float = self.performance.fps
        self.live = bool(realtime)
        self.loop = bool(loop)
        self._plan = self.performance.frame_plan()
        self._images: Dict[Any, Any] = {}  # (frame index, segment roi) -> its image
        self._regions = {}  # segment roi -> where its frames lie in the video's picture
        wanted: Dict[int, Set[Any]] = {}
        for index, roi_of in self._plan:
            wanted.setdefault(index, set()).add(roi_of)
        cap = open_video_file(self.performance.video, 'video %s' % self.performance.video)
        try:
            index = 0
            while len(self._images) < sum(len(v) for v in wanted.values()):
                ok, image = cap.read()
                if not ok or image is None:
                    raise PerformanceError('%s: video %s ended at frame %d, before frame %d it uses'
                                           % (self.performance.path, self.performance.video, index,
                                              max(wanted)))
                for roi_of in wanted.get(index, ()):
                    self._images[(index, roi_of)] = crop(image, roi_of).copy()
                    self._regions[roi_of] = crop_region(image.shape, roi_of)
                index += 1
        finally:
            cap.release()
        self._next = 0
        self._pacer = Pacer(self.live)

    @property
    def frame_size(self) -> Tuple[int, int]:  # type: ignore[override]
        """(width, height) of the frames it delivers (after every crop)."""
        image = crop(self._images[self._plan[0]], self.roi)
        return image.shape[1], image.shape[0]

    def read(self) -> Optional[Frame]:
        """The next frame of the plan (paced when live), None at the end unless looping."""
        if self._next >= len(self._plan):
            if not self.loop:
                return None
            self._next = 0
        key = self._plan[self._next]
        self._next += 1
        source_time = self.frames_read / self.fps
        self._pacer.wait(source_time)
        return self._frame(self._images[key], source_time, self._regions[key[1]])
