"""The perception loop: frames in, detections out, no ROS.

:class:`LandmarkPipeline` pulls frames from a source, runs the detector, and hands each
result to a callback. Live sources (cameras, paced videos, image topics) are read on
their own thread and only the newest frame is kept, so that when frames arrive faster
than MediaPipe runs, stale frames are dropped rather than queued and latency stays flat.
Files read as fast as possible are processed frame by frame, none dropped.

The publisher node wraps this loop; the ``landmarks`` CLI uses it directly.
"""

import collections
import time
from typing import Any, Callable, Deque, Optional, Tuple

from sk_tracking.perception.frame_grabber import LatestFrameGrabber
from sk_tracking.perception.sources import PUSH, Pacer

Result = collections.namedtuple('Result', ['frame', 'detection', 'latency_s'])
Result.__doc__ = """One processed frame.

Attributes:
    frame: the sources.Frame.
    detection: the perception.Detection.
    latency_s: seconds from the frame's capture stamp to the end of inference.
"""


#: Seconds a pooled live loop waits for a result before it looks for a new frame again.
LIVE_POLL_S = 0.003


class RateLimiter:
    """Keeps a loop at or below ``rate_hz`` (0 means no limit) without drifting.

    A :class:`sk_tracking.perception.sources.Pacer` on the call count: more than a period
    behind, the schedule starts again (no burst of catch-up calls).
    """

    def __init__(self, rate_hz: float, clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], Any] = time.sleep) -> None:
        self.period_s = 1.0 / rate_hz if rate_hz and rate_hz > 0 else 0.0
        self._pacer = Pacer(bool(self.period_s), max_lag_s=self.period_s, clock=clock, sleep=sleep)
        self._clock = clock
        self._calls = 0
        #: The earliest clock time the next slot can come (a period after the last one was
        #: taken; the pacer's own schedule is never later), None before the first.
        self._next_s: Optional[float] = None

    def wait(self) -> float:
        """Sleeps until the next slot; returns the seconds slept."""
        slept = self._pacer.wait(self._calls * self.period_s)
        self._calls += 1
        self._next_s = self._clock() + self.period_s
        return slept

    def ready(self) -> bool:
        """Without sleeping: True (and the slot taken) when the next slot has come."""
        if not self.period_s:
            return True
        if self._next_s is not None and self._clock() < self._next_s:
            return False
        self.wait()  # due now: takes the slot without sleeping
        return True


class RunningStats:
    """Frame rate and mean latency over the last ``window`` frames."""

    def __init__(self, window: int = 60) -> None:
        self._times: Deque[float] = collections.deque(maxlen=window)
        self._latencies: Deque[float] = collections.deque(maxlen=window)
        self._inference: Deque[float] = collections.deque(maxlen=window)
        self.frames = 0

    def add(self, t_s: float, latency_s: float, inference_s: float) -> None:
        """Counts one processed frame: its end time, latency and inference seconds."""
        self._times.append(t_s)
        self._latencies.append(latency_s)
        self._inference.append(inference_s)
        self.frames += 1

    @property
    def fps(self) -> float:
        """Frames per second between the first and last frame of the window (0 with fewer than 2)."""
        if len(self._times) < 2 or self._times[-1] <= self._times[0]:
            return 0.0
        return (len(self._times) - 1) / (self._times[-1] - self._times[0])

    @property
    def mean_latency_s(self) -> float:
        """Mean seconds from capture to the end of inference over the window."""
        return sum(self._latencies) / len(self._latencies) if self._latencies else 0.0

    @property
    def mean_inference_s(self) -> float:
        """Mean seconds of inference over the window."""
        return sum(self._inference) / len(self._inference) if self._inference else 0.0


class LandmarkPipeline:
    """Runs a detector over a frame source.

    Args:
        source: a :class:`sk_tracking.perception.sources.FrameSource`: ``delivery`` PULL
            (``read()``; read on a grabber thread when ``live``) or PUSH (``get(timeout_s)``
            returning the newest frame and ``ended``: an image topic).
        detector: a perception.LandmarkDetector (anything with ``process(image)``).
        rate_hz: upper bound on processed frames per second (0: as fast as possible).
        frame_timeout_s: a live source silent this long is reported through ``on_idle``.
    """

    def __init__(self, source: Any, detector: Any, rate_hz: float = 0.0, frame_timeout_s: float = 2.0) -> None:
        self.source = source
        self.detector = detector
        self.rate = RateLimiter(rate_hz)
        self.frame_timeout_s = frame_timeout_s
        self.stats = RunningStats()
        self._grabber: Optional[LatestFrameGrabber] = None
        # The grabber (and with it a paced video's clock) starts in run(), after warm_up().
        self._pushes = source.delivery == PUSH
        self._needs_grabber = source.live and not self._pushes

    @property
    def dropped(self) -> int:
        """Frames a live source delivered that were replaced by newer ones unprocessed."""
        holder = self._grabber if self._grabber is not None else self.source
        return holder.dropped

    def _next_frame(self, timeout_s: float) -> Tuple[Any, bool]:
        if self._grabber is not None:
            frame = self._grabber.get(timeout_s)
            if frame is None and self._grabber.error is not None:
                raise self._grabber.error
            return frame, self._grabber.ended
        if self._pushes:
            return self.source.get(timeout_s), self.source.ended
        frame = self.source.read()
        return frame, frame is None

    def warm_up(self, frame_size: Tuple[int, int]) -> float:
        """Runs the detector once on a blank frame, so that the first real frame is not slow.

        MediaPipe loads its models at the first inference (about a second here). A live
        source's clock starts when the pipeline starts reading it; warming up before that
        keeps a real-time video from dropping its first frames while the models load. A
        blank frame finds nobody, so it leaves no tracking state behind.

        Args:
            frame_size: (width, height) in pixels of the source's frames.

        Returns:
            The seconds the warm-up inference took.
        """
        if hasattr(self.detector, 'warm_up'):
            return self.detector.warm_up(frame_size)  # a pool: every worker once
        import numpy as np
        width, height = frame_size
        t0 = time.monotonic()
        self.detector.process(np.zeros((int(height), int(width), 3), np.uint8))
        return time.monotonic() - t0

    def run(self, on_result: Callable[[Result], Any], should_stop: Callable[[], bool] = lambda: False,
            on_idle: Optional[Callable[[float], Any]] = None, max_frames: Optional[int] = None,
            before_process: Optional[Callable[[Any], Any]] = None) -> str:
        """Processes frames until the source ends, ``should_stop()`` or ``max_frames``.

        Args:
            on_result: called with a :class:`Result` for every processed frame.
            should_stop: polled between frames.
            on_idle: called with the seconds since the last frame whenever a live source
                has been silent for ``frame_timeout_s`` (then again each timeout).
            max_frames: stop after this many frames.
            before_process: called with each frame before the detector runs on it (the
                video-time publisher advances /clock there, so the simulator steps while
                MediaPipe works).

        Returns:
            'ended' when the source ran out, 'stopped' otherwise.
        """
        if self._needs_grabber and self._grabber is None:
            self._grabber = LatestFrameGrabber(self.source)
        if getattr(self.detector, 'workers', 1) > 1:
            try:
                return self._run_pooled(on_result, should_stop, on_idle, max_frames, before_process)
            finally:
                if self._grabber is not None:
                    self._grabber.close()
        last_frame_t = time.monotonic()
        poll_s = min(0.1, self.frame_timeout_s)
        try:
            while not should_stop():
                if max_frames is not None and self.stats.frames >= max_frames:
                    return 'stopped'
                self.rate.wait()
                frame, ended = self._next_frame(poll_s)
                if frame is None:
                    if ended:
                        return 'ended'
                    last_frame_t = self._report_idle(on_idle, last_frame_t)
                    continue
                last_frame_t = time.monotonic()
                if before_process is not None:
                    before_process(frame)
                detection = self.detector.process(frame.image)
                latency_s = max(0.0, time.time() - frame.stamp_s)
                self.stats.add(time.monotonic(), latency_s, detection.inference_s)
                on_result(Result(frame, detection, latency_s))
            return 'stopped'
        finally:
            if self._grabber is not None:
                self._grabber.close()

    def _report_idle(self, on_idle: Optional[Callable[[float], Any]], last_frame_t: float) -> float:
        """Calls ``on_idle(silent_s)`` once no frame came for ``frame_timeout_s``; the new last-frame time."""
        silent_s = time.monotonic() - last_frame_t
        if on_idle is not None and silent_s >= self.frame_timeout_s:
            on_idle(silent_s)
            return time.monotonic()
        return last_frame_t

    def _run_pooled(self, on_result: Callable[[Result], Any], should_stop: Callable[[], bool],
                    on_idle: Optional[Callable[[float], Any]], max_frames: Optional[int],
                    before_process: Optional[Callable[[Any], Any]]) -> str:
        """:meth:`run` over a DetectorPool: up to one frame per worker in flight, results in order.

        A live source is asked for a frame only when a worker is free, so its newest-frame
        slot still holds at most one frame and nothing queues: the workers only shorten the
        wait. A recorded source is read ahead by one frame per worker. ``before_process``
        is called for each frame, in order, when it becomes the oldest in flight (just
        before its result is waited for), so in video time /clock still moves frame by
        frame while the next frames' inference runs.
        """
        pool = self.detector
        live = self._grabber is not None or self._pushes
        poll_s = min(0.1, self.frame_timeout_s)
        last_frame_t = time.monotonic()
        in_flight: Deque[Any] = collections.deque()  # frames submitted, oldest first
        announced = None  # the oldest frame before_process was called for
        ended = False
        submitted = 0
        while not should_stop():
            if max_frames is not None and self.stats.frames >= max_frames:
                return 'stopped'
            if ended and not in_flight:
                return 'ended'
            took = False
            if not ended and not pool.full and (max_frames is None or submitted < max_frames) \
                    and (not in_flight or self.rate.ready()):
                if not in_flight:
                    self.rate.wait()
                frame, ended = self._next_frame(poll_s if not in_flight else 0.0)
                if frame is not None:
                    last_frame_t = time.monotonic()
                    pool.submit(frame.image)
                    in_flight.append(frame)
                    submitted += 1
                    took = True
                elif not in_flight:
                    if ended:
                        return 'ended'
                    last_frame_t = self._report_idle(on_idle, last_frame_t)
                    continue
            if not in_flight:
                continue
            if took and not pool.full and not live:
                continue  # read ahead: one frame per worker
            head = in_flight[0]
            if announced is not head:
                announced = head
                if before_process is not None:
                    before_process(head)
            # A live source may bring a frame for a free worker meanwhile: look again soon.
            taken = pool.take(LIVE_POLL_S if live and not pool.full and not ended else poll_s)
            if taken is None:
                continue
            in_flight.popleft()
            detection = taken[2]
            latency_s = max(0.0, time.time() - head.stamp_s)
            self.stats.add(time.monotonic(), latency_s, detection.inference_s)
            on_result(Result(head, detection, latency_s))
        return 'stopped'
