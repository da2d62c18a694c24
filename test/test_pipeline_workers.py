"""The perception loop over a pool of workers (real processes, test/pool_fakes.py's detector).

Recorded sources: every frame, published in frame order with its own stamp, however the
workers finish; /clock's hook (before_process) is called in frame order while the next
frames are already being worked on. Live sources: a frame is taken only for a free worker,
so newer frames replace older ones in the newest-frame slot and nothing queues.
"""

import threading
import time

import pytest

from pool_fakes import FakeDetector, frame
from sk_tracking.perception.pipeline import LandmarkPipeline
from sk_tracking.perception.sources import Frame, FrameSource
from sk_tracking.perception.worker_pool import DetectorPool, WorkerDiedError

DEADLINE_S = 60.0
# system: starts worker processes (make test only, not make test-fast)
pytestmark = pytest.mark.system


class ListSource(FrameSource):
    """A recorded source: frames read one by one, none dropped."""

    live = False
    description = 'list'

    def __init__(self, images):
        self.frames = [Frame(image, i, 1000.0 + 0.1 * i, 0.1 * i, None) for i, image in enumerate(images)]
        self._next = 0

    def read(self):
        if self._next >= len(self.frames):
            return None
        self._next += 1
        return self.frames[self._next - 1]

    def close(self):
        pass


class CameraSource(FrameSource):
    """A live source: a new frame every ``period_s`` (the pipeline reads it through its grabber)."""

    live = True
    description = 'camera'

    def __init__(self, period_s, delay_ms, count):
        self.period_s, self.delay_ms, self.count = period_s, delay_ms, count
        self.index = 0
        self.closed = threading.Event()

    def read(self):
        if self.index >= self.count or self.closed.is_set():
            return None
        time.sleep(self.period_s)
        self.index += 1
        return Frame(frame(self.index % 250, delay_ms=self.delay_ms), self.index, time.time(), None, None)

    def close(self):
        self.closed.set()


@pytest.fixture
def pool():
    pool = DetectorPool(FakeDetector, {}, workers=2)
    yield pool
    pool.close()


def test_recorded_frames_come_out_in_order_with_their_own_stamps(pool):
    # Even frames (worker 0) are slow, odd frames (worker 1) fast: odd ones finish first.
    source = ListSource([frame(i, delay_ms=120 if i % 2 == 0 else 0) for i in range(8)])
    results = []
    outcome = LandmarkPipeline(source, pool).run(results.append)
    assert outcome == 'ended'
    assert [r.frame.index for r in results] == list(range(8))
    assert [r.detection.landmarks['pose'][0, 0] for r in results] == list(range(8))
    assert [r.frame.stamp_s for r in results] == [1000.0 + 0.1 * i for i in range(8)]
    done = [r.detection.landmarks['pose'][0, 3] for r in results]
    assert any(done[i + 1] < done[i] for i in range(0, 8, 2)), 'no frame finished out of order'
    assert [int(r.detection.landmarks['pose'][0, 2]) for r in results] == [pool.pids[i % 2] for i in range(8)]


def test_video_time_hook_runs_in_order_while_next_frames_are_worked_on(pool):
    source = ListSource([frame(i, delay_ms=60) for i in range(6)])
    events = []
    outstanding = []

    def before(f):
        events.append(('clock', f.index))
        outstanding.append(pool.outstanding)

    LandmarkPipeline(source, pool).run(lambda r: events.append(('result', r.frame.index)), before_process=before)
    assert events == [(kind, i) for i in range(6) for kind in ('clock', 'result')]
    # the next frame was already handed out when the current one's clock moved
    assert outstanding[:5] == [2] * 5


def test_live_frames_wait_only_for_a_free_worker(pool):
    # Frames every 10 ms, 80 ms of work on two workers: most frames must be dropped, not queued.
    camera = CameraSource(0.01, 80, 10 ** 6)
    pipeline = LandmarkPipeline(camera, pool)
    results = []
    submits = []
    real_submit = pool.submit

    def spy_submit(image, tag=None):
        submits.append(pool.outstanding)
        return real_submit(image, tag)

    pool.submit = spy_submit
    t0 = time.monotonic()
    outcome = pipeline.run(results.append, should_stop=lambda: time.monotonic() - t0 > DEADLINE_S, max_frames=12)
    assert outcome == 'stopped' and len(results) == 12
    assert max(submits) < 2, 'a frame was taken while every worker was busy'
    indices = [r.frame.index for r in results]
    assert indices == sorted(indices)
    assert pipeline.dropped > 0
    assert indices[-1] - indices[0] > len(indices), 'consecutive frames: they queued instead of being dropped'


def test_a_dead_worker_ends_the_loop_with_its_error(pool):
    source = ListSource([frame(0), frame(1, action=255), frame(2)])
    results = []
    with pytest.raises(WorkerDiedError, match='worker 1 died'):
        LandmarkPipeline(source, pool).run(results.append)
    assert [r.frame.index for r in results] == [0]


def test_stop_ends_the_loop_with_frames_in_flight(pool):
    source = ListSource([frame(i, delay_ms=200) for i in range(20)])
    results = []
    outcome = LandmarkPipeline(source, pool).run(results.append, should_stop=lambda: len(results) >= 3)
    assert outcome == 'stopped' and len(results) == 3
