"""The newest frame of a live pull source, read on a thread of its own.

The pipeline reads a live :data:`sk_tracking.perception.sources.PULL` source (a camera, a
video paced in real time) through a :class:`LatestFrameGrabber`, so a consumer slower
than the source never builds a backlog.
"""

import threading
from typing import Optional

from sk_tracking.perception.sources import Frame, FrameSource


class LatestFrameGrabber:
    """Reads a live source on its own thread and keeps only the newest frame.

    A consumer slower than the camera then always gets the freshest frame and never a
    backlog: latency stays flat however fast frames arrive. ``dropped`` counts frames
    replaced before anyone took them.

    Args:
        source: a :class:`FrameSource`.
    """

    def __init__(self, source: FrameSource):
        self.source = source
        self.dropped = 0
        self.error: Optional[BaseException] = None
        self._cond = threading.Condition()
        self._frame: Optional[Frame] = None
        self._ended = False
        self._stop = False
        self._thread = threading.Thread(target=self._run, name='frame-grabber', daemon=True)
        self._thread.start()

    def _run(self) -> None:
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

    def get(self, timeout_s: float = 1.0) -> Optional[Frame]:
        """The newest frame not yet taken; None on timeout or at the end (see ``ended``)."""
        with self._cond:
            if self._frame is None and not self._ended:
                self._cond.wait(timeout_s)
            frame, self._frame = self._frame, None
            return frame

    @property
    def ended(self) -> bool:
        with self._cond:
            return self._ended and self._frame is None

    def close(self) -> None:
        self._stop = True
        self._thread.join(timeout=2.0)
        self.source.close()
