"""The perception loop: rate limiting, dropping stale frames, ending and idling."""

import time

import numpy as np

from sk_tracking.perception.landmark_detector import Detection
from sk_tracking.perception.pipeline import LandmarkPipeline, RateLimiter, RunningStats
from sk_tracking.perception.sources import PUSH, Frame, FrameSource


class FakeClock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t

    def sleep(self, s):
        self.t += s


def test_rate_limiter_spaces_calls_by_its_period():
    clock = FakeClock()
    limiter = RateLimiter(10.0, clock=clock, sleep=clock.sleep)
    stamps = []
    for _ in range(5):
        limiter.wait()
        stamps.append(clock.t)
    assert np.allclose(np.diff(stamps), 0.1)


def test_rate_limiter_restarts_after_falling_behind():
    clock = FakeClock()
    limiter = RateLimiter(10.0, clock=clock, sleep=clock.sleep)
    limiter.wait()
    clock.t += 5.0  # a long stall must not cause a burst of catch-up frames
    assert limiter.wait() == 0.0
    assert limiter.wait() > 0.0


def test_no_rate_means_no_waiting():
    assert RateLimiter(0).wait() == 0.0


def test_rate_limiter_ready_takes_a_due_slot_without_sleeping():
    # The pooled loop asks ready() while frames are in flight: it must never sleep there.
    clock = FakeClock()
    limiter = RateLimiter(10.0, clock=clock, sleep=clock.sleep)
    assert limiter.ready()  # the first slot is due at once
    assert not limiter.ready() and clock.t == 0.0  # the next is 0.1 s away: no, and no sleep
    clock.t = 0.05
    assert not limiter.ready() and clock.t == 0.05
    clock.t = 0.1
    assert limiter.ready() and clock.t == 0.1
    assert RateLimiter(0).ready()


def test_running_stats_fps():
    stats = RunningStats()
    for i in range(11):
        stats.add(i * 0.05, 0.01, 0.005)
    assert abs(stats.fps - 20.0) < 1e-6
    assert stats.frames == 11


class SlowDetector:
    def __init__(self, delay_s):
        self.delay_s = delay_s
        self.seen = []

    def process(self, image):
        time.sleep(self.delay_s)
        self.seen.append(int(image[0, 0, 0]))
        return Detection({}, image.shape[1], image.shape[0], self.delay_s)


class ListSource(FrameSource):
    def __init__(self, n, live, period_s=0.0):
        self.n, self.live, self.period_s, self.i = n, live, period_s, 0
        self.description = 'list'

    def read(self):
        if self.i >= self.n:
            return None
        if self.period_s:
            time.sleep(self.period_s)
        image = np.full((4, 4, 3), self.i % 256, np.uint8)
        self.i += 1
        return Frame(image, self.i - 1, time.time(), 0.0)

    def close(self):
        pass


def test_file_source_processes_every_frame():
    detector = SlowDetector(0.001)
    outcome = LandmarkPipeline(ListSource(20, live=False), detector).run(lambda r: None)
    assert outcome == 'ended'
    assert detector.seen == list(range(20))


def test_live_source_faster_than_inference_drops_stale_frames_and_latency_stays_flat():
    detector = SlowDetector(0.02)  # 50 frames/s of inference against 500 frames/s of input
    pipeline = LandmarkPipeline(ListSource(250, live=True, period_s=0.002), detector)
    latencies = []
    pipeline.run(lambda r: latencies.append(r.latency_s))
    assert pipeline.dropped > 80
    assert detector.seen == sorted(detector.seen)
    # Queued frames would make latency grow frame after frame; dropped ones keep it flat.
    assert max(latencies[-5:]) < 0.1


def test_max_frames_and_should_stop():
    pipeline = LandmarkPipeline(ListSource(50, live=False), SlowDetector(0))
    assert pipeline.run(lambda r: None, max_frames=5) == 'stopped'
    assert pipeline.stats.frames == 5
    calls = []
    assert LandmarkPipeline(ListSource(50, live=False), SlowDetector(0)).run(
        lambda r: calls.append(r), should_stop=lambda: len(calls) >= 3) == 'stopped'


class SilentSource(FrameSource):
    delivery = PUSH
    live = True
    description = 'silent'
    ended = False

    def get(self, timeout_s):
        time.sleep(timeout_s)
        return None


def test_silent_live_source_reports_idle():
    idles = []
    pipeline = LandmarkPipeline(SilentSource(), SlowDetector(0), frame_timeout_s=0.2)
    t0 = time.monotonic()
    pipeline.run(lambda r: None, should_stop=lambda: time.monotonic() - t0 > 0.9,
                 on_idle=idles.append)
    assert len(idles) >= 2
    assert all(s >= 0.2 for s in idles)


class SizeDetector(SlowDetector):
    def __init__(self):
        super().__init__(0)
        self.shapes = []

    def process(self, image):
        self.shapes.append(image.shape)
        return super().process(image)


def test_warm_up_runs_the_detector_once_on_a_blank_frame_of_the_sources_size():
    detector = SizeDetector()
    pipeline = LandmarkPipeline(ListSource(3, live=False), detector)
    assert pipeline.warm_up((64, 48)) >= 0.0
    assert detector.shapes == [(48, 64, 3)] and detector.seen == [0]
    assert pipeline.stats.frames == 0  # the warm-up is not a frame


def test_a_live_source_is_not_read_before_run():
    # A paced video's clock starts at its first read: warming up must come before it.
    source = ListSource(5, live=True)
    pipeline = LandmarkPipeline(source, SlowDetector(0))
    pipeline.warm_up((4, 4))
    time.sleep(0.2)
    assert source.i == 0
    assert pipeline.run(lambda r: None) == 'ended'
    assert source.i == 5


def test_before_process_sees_each_frame_before_the_detector():
    order = []
    detector = SlowDetector(0)
    original = detector.process
    detector.process = lambda image: order.append(('detect', int(image[0, 0, 0]))) or original(image)
    LandmarkPipeline(ListSource(3, live=False), detector).run(
        lambda r: order.append(('result', r.frame.index)),
        before_process=lambda frame: order.append(('before', frame.index)))
    assert order == [(step, i) for i in range(3) for step in ('before', 'detect', 'result')]
