"""The worker pool's logic with real processes and a fake detector (test/pool_fakes.py).

Frames go out in turn (frame i to worker i mod N), results come back in order even when a
later frame finishes first, each worker keeps its own state, a dead or failing worker is an
error naming it (never a hang), and close() ends every worker promptly.
"""

import os
import signal
import time

import pytest

from pool_fakes import DIE_CODE, FakeDetector, frame
from sk_tracking.perception.worker_pool import (DetectorPool, OrderBook, StartCancelled, WorkerCountError,
                                                WorkerDiedError, WorkerError, WorkerFailedError, check_worker_count)

DEADLINE_S = 30.0
# system: starts worker processes (make test only, not make test-fast)
pytestmark = pytest.mark.system


@pytest.fixture
def pool2():
    pool = DetectorPool(FakeDetector, {}, workers=2)
    yield pool
    pool.close()


def test_order_book_hands_frames_out_in_turn():
    book = OrderBook(3)
    assert [book.submit()[1] for _ in range(3)] == [0, 1, 2]
    assert book.full
    with pytest.raises(WorkerError):
        book.submit()
    with pytest.raises(WorkerError, match='out of order'):
        book.taken(1)
    book.taken(0)
    assert book.submit() == (3, 0)
    assert book.oldest()[:2] == (1, 1)


@pytest.mark.parametrize('bad', [0, 9, -1, 2.5, 'two', True, None])
def test_worker_count_is_bounded(bad):
    with pytest.raises(WorkerCountError, match='parameter workers'):
        check_worker_count(bad)


@pytest.mark.parametrize('bad', [0, 9, 2.5, 'two', True])
def test_publisher_refuses_a_bad_workers_parameter(bad):
    from sk_tracking.core.params import MISSING, ParameterError
    from sk_tracking.perception.publisher_config import publisher_config
    with pytest.raises(ParameterError, match='^parameter workers '):
        publisher_config(lambda name: bad if name == 'workers' else MISSING)


def test_publisher_workers_default_to_one():
    from sk_tracking.core.params import MISSING
    from sk_tracking.perception.publisher_config import publisher_config
    assert publisher_config(lambda name: MISSING).workers == 1
    assert publisher_config(lambda name: 3 if name == 'workers' else MISSING).workers == 3


def test_worker_count_accepts_whole_numbers():
    assert check_worker_count(2) == 2 and check_worker_count(8.0) == 8


def test_results_come_in_order_when_a_later_frame_finishes_first(pool2):
    pool2.submit(frame(10, delay_ms=250), tag='a')
    pool2.submit(frame(11, delay_ms=0), tag='b')
    first = pool2.take(DEADLINE_S)
    second = pool2.take(DEADLINE_S)
    assert (first[1], second[1]) == ('a', 'b')
    assert first[2].landmarks['pose'][0, 0] == 10 and second[2].landmarks['pose'][0, 0] == 11
    # frame 11 really finished before frame 10: the order is the pool's, not the clock's
    assert second[2].landmarks['pose'][0, 3] < first[2].landmarks['pose'][0, 3]


def test_frame_i_goes_to_worker_i_mod_n_and_each_keeps_its_state():
    with DetectorPool(FakeDetector, {}, workers=3) as pool:
        seen = []
        for i in range(9):
            if pool.full:
                seen.append(pool.take(DEADLINE_S)[2].landmarks['pose'][0])
            pool.submit(frame(i, delay_ms=(7 * i) % 20))
        while pool.outstanding:
            seen.append(pool.take(DEADLINE_S)[2].landmarks['pose'][0])
        assert [int(r[0]) for r in seen] == list(range(9))
        assert [int(r[2]) for r in seen] == [pool.pids[i % 3] for i in range(9)]
        assert [int(r[1]) for r in seen] == [i // 3 + 1 for i in range(9)]


def test_warm_up_leaves_the_turn_at_worker_zero(pool2):
    pool2.submit(frame(1))  # worker 0: the turn is at worker 1 now
    pool2.warm_up((16, 12))
    pool2.submit(frame(2))
    assert int(pool2.take(DEADLINE_S)[2].landmarks['pose'][0, 2]) == pool2.pids[0]


def test_a_worker_that_exits_is_reported_with_its_exit_code(pool2):
    pool2.submit(frame(0))
    pool2.submit(frame(1, action=255))
    pool2.take(DEADLINE_S)
    t0 = time.monotonic()
    with pytest.raises(WorkerDiedError, match='worker 1 died') as info:
        pool2.take(DEADLINE_S)
    assert info.value.exitcode == DIE_CODE
    assert time.monotonic() - t0 < DEADLINE_S


def test_a_killed_worker_is_reported_not_waited_for(pool2):
    pool2.submit(frame(0, delay_ms=250))
    os.kill(pool2.pids[0], signal.SIGKILL)
    t0 = time.monotonic()
    with pytest.raises(WorkerDiedError, match='worker 0 died') as info:
        pool2.take(DEADLINE_S)  # the death itself must end the wait, not the deadline
    assert time.monotonic() - t0 < DEADLINE_S / 2
    assert info.value.exitcode == -signal.SIGKILL


def test_a_frame_sent_to_a_dead_worker_is_reported(pool2):
    os.kill(pool2.pids[0], signal.SIGKILL)
    deadline = time.monotonic() + DEADLINE_S
    while any(p.pid == pool2.pids[0] and p.is_alive() for p in pool2._procs) and time.monotonic() < deadline:
        time.sleep(0.01)
    with pytest.raises(WorkerDiedError, match='worker 0'):
        pool2.submit(frame(0))
        pool2.take(DEADLINE_S)


def test_a_failing_detector_is_reported_with_its_error(pool2):
    pool2.submit(frame(3, action=254))
    with pytest.raises(WorkerFailedError, match='worker 0 failed on frame 0: ValueError: fake failure on frame 3'):
        pool2.take(DEADLINE_S)


def test_a_worker_that_cannot_build_its_detector_stops_the_start():
    with pytest.raises(WorkerError, match='could not start: TypeError'):
        DetectorPool(FakeDetector, {'no_such_setting': 1}, workers=2)


def test_workers_ignore_sigint_and_close_ends_them_promptly(pool2):
    for pid in pool2.pids:
        os.kill(pid, signal.SIGINT)  # as a Ctrl-C to the process group
    pool2.submit(frame(0))
    assert pool2.take(DEADLINE_S) is not None  # still working: the parent decides
    pool2.submit(frame(1, delay_ms=200))
    procs = list(pool2._procs)
    t0 = time.monotonic()
    pool2.close()
    assert time.monotonic() - t0 < 10.0
    assert not any(p.is_alive() for p in procs)


def test_a_stop_during_the_start_ends_it_at_once_and_the_workers_too():
    procs = []

    def should_stop():
        return True  # a SIGINT right after the workers were started

    real = DetectorPool.close

    def spy_close(pool):
        procs.extend(pool._procs)
        real(pool)

    DetectorPool.close = spy_close
    try:
        t0 = time.monotonic()
        with pytest.raises(StartCancelled):
            DetectorPool(FakeDetector, {'solution': 'fake'}, workers=2, should_stop=should_stop)
        assert time.monotonic() - t0 < 10.0
    finally:
        DetectorPool.close = real
    assert procs and not any(p.is_alive() for p in procs)
