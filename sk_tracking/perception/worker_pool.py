"""Frame-parallel inference: a pool of detector processes behind the detector interface.

One MediaPipe graph uses about one core; a second graph in a second process runs beside
it. :class:`DetectorPool` starts ``workers`` processes (``spawn``: MediaPipe's graph is
created inside each worker, never inherited), and hands frames out strictly in turn:
frame ``i`` (the i-th submitted) goes to worker ``i mod N``. Each worker keeps its own
tracking state over the frames it sees, so for a given N the results depend only on the
frames, never on timing. Results come back in submission order (:meth:`take` returns the
oldest outstanding frame's result; each worker answers its frames in the order it got
them, so the oldest frame's result is the next message on its worker's pipe).

Images cross the process boundary pickled (numpy arrays pickle as one buffer: about a
millisecond for a 640x480 frame each way here, against tens of milliseconds of
inference; ``tools/bench.py`` measures it).

A worker that dies (killed, crashed) makes the next :meth:`submit` or :meth:`take` that
needs it raise :class:`WorkerDiedError`, naming the worker and its exit code; an
exception inside a worker's detector comes back as :class:`WorkerFailedError`. Workers
ignore SIGINT (a Ctrl-C reaches the whole process group): the parent ends them in
:meth:`close`, and a worker whose parent is gone ends at the closed pipe.

``spawn`` runs the parent's main script again in each worker (as ``__mp_main__``): a
script that builds a pool keeps its work under ``if __name__ == '__main__':``, as every
node in scripts/ does.
"""

import collections
import multiprocessing
import os
import signal
import time
from typing import Any, Callable, Deque, List, Optional, Tuple, Union, cast

from sk_tracking.core.errors import ConfigurationError, RuntimeFailure
from sk_tracking.perception.landmark_detector import LandmarkDetector, detector_layout
from sk_tracking.perception.layout import DEFAULT_PARTS
#: Bounds of the ``workers`` parameter.
MIN_WORKERS = 1
MAX_WORKERS = 8
#: Wall seconds a worker may take to import MediaPipe and build its graph.
START_TIMEOUT_S = 120.0
#: Wall seconds :meth:`DetectorPool.close` gives the workers to end by themselves (finish a
#: frame, close the graph) before terminating them: shutdown stays prompt on a busy machine.
CLOSE_TIMEOUT_S = 1.0
#: How often a wait for a result looks whether the worker is still alive.
ALIVE_POLL_S = 0.05


class WorkerCountError(ConfigurationError):
    """A worker count outside MIN_WORKERS..MAX_WORKERS."""


class WorkerError(RuntimeFailure):
    """A worker of the pool cannot go on; the message names it."""


class WorkerDiedError(WorkerError):
    """A worker process ended (killed or crashed) while the pool needed it."""

    def __init__(self, index: int, exitcode: Optional[int]) -> None:
        self.index = index
        self.exitcode = exitcode
        super().__init__('detector worker %d died (exit code %s)' % (index, exitcode))


class WorkerFailedError(WorkerError):
    """The detector inside a worker raised; the message carries its error."""


class StartCancelled(RuntimeFailure):
    """``should_stop()`` became true while the workers were starting (a shutdown): not an error."""


def check_worker_count(workers: Any, name: str = 'workers') -> int:
    """The worker count as an int, or :class:`WorkerCountError` naming ``name``."""
    if isinstance(workers, bool) or not isinstance(workers, int):
        try:
            as_float = float(workers)
        except (TypeError, ValueError):
            as_float = None
        if isinstance(workers, bool) or as_float is None or as_float != int(as_float):
            raise WorkerCountError('parameter %s must be an integer from %d to %d, got %r'
                                   % (name, MIN_WORKERS, MAX_WORKERS, workers))
        workers = int(as_float)
    if not MIN_WORKERS <= workers <= MAX_WORKERS:
        raise WorkerCountError('parameter %s must be an integer from %d to %d, got %d'
                               % (name, MIN_WORKERS, MAX_WORKERS, workers))
    return workers


def _worker_main(conn: Any, factory: Callable[..., Any], kwargs: dict, index: int) -> None:
    """A worker process: builds its detector, then answers (seq, image) until None or EOF.

    It ends with ``os._exit`` once its detector is closed: the interpreter's own teardown
    after MediaPipe took over a second on a busy machine, which a shutdown should not wait for.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent ends us, not a Ctrl-C
    try:
        _serve(conn, factory, kwargs, index)
    finally:
        conn.close()
        os._exit(0)


def _serve(conn: Any, factory: Callable[..., Any], kwargs: dict, index: int) -> None:
    try:
        detector = factory(**kwargs)
    except Exception as exc:  # sent to the parent, which raises it with the worker's name
        conn.send(('error', None, '%s: %s' % (type(exc).__name__, exc)))
        return
    conn.send(('ready', index, None))
    try:
        while True:
            try:
                item = conn.recv()
            except (EOFError, OSError):
                return  # the parent is gone
            if item is None:
                return
            seq, image = item
            try:
                detection = detector.process(image)
            except Exception as exc:  # the parent raises it as WorkerFailedError
                conn.send(('error', seq, '%s: %s' % (type(exc).__name__, exc)))
                continue
            conn.send(('result', seq, detection))
    finally:
        close = getattr(detector, 'close', None)
        if close is not None:
            close()


class OrderBook:
    """The bookkeeping of frames handed out in turn and taken back in order.

    Sequence numbers count submissions from 0; ``seq`` goes to worker ``seq % workers``.
    Pure logic, no processes: :class:`DetectorPool` uses it, and its tests check it.

    Args:
        workers: the number of workers.
    """

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self.next_seq = 0
        self._pending: Deque[Tuple[int, Any]] = collections.deque()  # (seq, tag), oldest first

    def submit(self, tag: Any = None) -> Tuple[int, int]:
        """Books the next frame; returns (seq, worker index)."""
        if self.full:
            raise WorkerError('every worker already has a frame: take the oldest result first')
        seq = self.next_seq
        self.next_seq += 1
        self._pending.append((seq, tag))
        return seq, seq % self.workers

    @property
    def full(self) -> bool:
        """True when every worker has a frame not yet taken back."""
        return len(self._pending) >= self.workers

    @property
    def outstanding(self) -> int:
        """Frames booked and not taken back."""
        return len(self._pending)

    def oldest(self) -> Optional[Tuple[int, int, Any]]:
        """(seq, worker index, tag) of the oldest frame not taken back, or None."""
        if not self._pending:
            return None
        seq, tag = self._pending[0]
        return seq, seq % self.workers, tag

    def taken(self, seq: int) -> None:
        """Marks the oldest frame taken back; ``seq`` must be it (results come in order)."""
        oldest = self.oldest()
        if oldest is None or oldest[0] != seq:
            raise WorkerError('result of frame %s arrived out of order (expected %s)'
                              % (seq, None if oldest is None else oldest[0]))
        self._pending.popleft()

    def clear(self) -> None:
        """Forgets every booked frame (the pool is closing or starting over)."""
        self._pending.clear()


class DetectorPool:
    """``workers`` detector processes, fed in turn, answering in order.

    Args:
        factory: a picklable callable building the detector inside a worker (a class
            such as LandmarkDetector); it must be importable by module and name.
        kwargs: its keyword arguments (picklable).
        workers: MIN_WORKERS..MAX_WORKERS.
        layout: the detectors' Layout (the parent needs it without a graph of its own).
        start_method: 'spawn' or 'forkserver' (fork would copy the parent's threads).
        start_timeout_s: wall seconds every worker may take to become ready.
        should_stop: polled while the workers start (rospy.is_shutdown): a SIGINT then
            ends the start at once instead of after every worker has loaded MediaPipe.

    Raises:
        WorkerCountError: on a bad worker count.
        WorkerError: when a worker cannot build its detector or does not start in time.
        StartCancelled: ``should_stop()`` became true first (the workers are ended).
    """

    def __init__(self, factory: Callable[..., Any], kwargs: dict, workers: int = 1, layout: Any = None,
                 start_method: str = 'spawn', start_timeout_s: float = START_TIMEOUT_S,
                 should_stop: Optional[Callable[[], bool]] = None) -> None:
        self.workers = check_worker_count(workers)
        if start_method not in ('spawn', 'forkserver'):
            raise ValueError('start_method must be spawn or forkserver, got %r' % (start_method,))
        self.layout = layout
        self.book = OrderBook(self.workers)
        self.transfer_s: Deque[float] = collections.deque(maxlen=100)  # seconds per conn.send of a frame
        self.closed = False
        self._should_stop = should_stop
        ctx: Any = multiprocessing.get_context(start_method)  # a spawn or forkserver context (typeshed: BaseContext)
        self._conns, self._procs = [], []
        try:
            for index in range(self.workers):
                parent, child = ctx.Pipe()
                proc = ctx.Process(target=_worker_main, args=(child, factory, dict(kwargs), index),
                                   name='detector-worker-%d' % index, daemon=True)
                proc.start()
                child.close()
                self._conns.append(parent)
                self._procs.append(proc)
            deadline = time.monotonic() + start_timeout_s
            for index in range(self.workers):
                kind, _, info = self._receive(index, deadline, 'start')
                if kind == 'error':
                    raise WorkerError('detector worker %d could not start: %s' % (index, info))
        except BaseException:
            self.close()
            raise

    @property
    def pids(self) -> List[Optional[int]]:
        """The workers' process ids, worker 0 first."""
        return [p.pid for p in self._procs]

    def _dead(self, index: int) -> WorkerDiedError:
        proc = self._procs[index]
        proc.join(timeout=1.0)
        return WorkerDiedError(index, proc.exitcode)

    def _receive(self, index: int, deadline: Optional[float], what: str) -> Any:
        """The next message of worker ``index``; None when ``deadline`` passes first."""
        conn, proc = self._conns[index], self._procs[index]
        while True:
            left = None if deadline is None else deadline - time.monotonic()
            if left is not None and left <= 0:
                if what == 'start':
                    raise WorkerError('detector worker %d did not start within the deadline' % index)
                return None
            try:
                if conn.poll(ALIVE_POLL_S if left is None else max(0.0, min(ALIVE_POLL_S, left))):
                    return conn.recv()
            except (EOFError, OSError):
                raise self._dead(index) from None
            if what == 'start' and self._should_stop is not None and self._should_stop():
                raise StartCancelled('stopped while detector worker %d was starting' % index)
            if not proc.is_alive():
                # Its last message may still be in the pipe: read it before calling it dead.
                try:
                    if conn.poll(0):
                        return conn.recv()
                except (EOFError, OSError):
                    pass
                raise self._dead(index)

    @property
    def full(self) -> bool:
        """True when every worker has a frame whose result was not taken yet."""
        return self.book.full

    @property
    def outstanding(self) -> int:
        """Frames submitted and not taken back."""
        return self.book.outstanding

    def submit(self, image: Any, tag: Any = None) -> int:
        """Hands ``image`` to the next worker in turn; returns its sequence number.

        Raises:
            WorkerError: when every worker is busy (take a result first).
            WorkerDiedError: when that worker is gone.
        """
        seq, index = self.book.submit(tag)
        t0 = time.perf_counter()
        try:
            self._conns[index].send((seq, image))
        except (BrokenPipeError, EOFError, OSError):
            raise self._dead(index) from None
        self.transfer_s.append(time.perf_counter() - t0)
        return seq

    def oldest_tag(self) -> Any:
        """The ``tag`` given with the oldest outstanding frame (KeyError-free: None if none)."""
        oldest = self.book.oldest()
        return None if oldest is None else oldest[2]

    def take(self, timeout_s: Optional[float] = None) -> Optional[Tuple[int, Any, Any]]:
        """The oldest outstanding frame's (seq, tag, detection); None if not ready in ``timeout_s``.

        Raises:
            WorkerDiedError: its worker died.
            WorkerFailedError: its worker's detector raised on the frame.
        """
        oldest = self.book.oldest()
        if oldest is None:
            raise WorkerError('no frame outstanding')
        seq, index, tag = oldest
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        message = self._receive(index, deadline, 'result')
        if message is None:
            return None
        kind, got_seq, payload = message
        self.book.taken(got_seq)
        if kind == 'error':
            raise WorkerFailedError('detector worker %d failed on frame %d: %s' % (index, seq, payload))
        return seq, tag, payload

    def process(self, image: Any) -> Any:
        """One frame through the pool, waited for (the detector interface; no overlap)."""
        while self.outstanding:
            self.take()
        self.submit(image)
        return cast(Tuple[int, Any, Any], self.take())[2]  # without a timeout take waits: never None

    def warm_up(self, frame_size: Tuple[int, int]) -> float:
        """One blank frame through every worker (MediaPipe loads its models at the first one).

        A blank frame finds nobody, so no tracking state is left behind. Returns the wall seconds.
        """
        import numpy as np
        width, height = frame_size
        blank = np.zeros((int(height), int(width), 3), np.uint8)
        t0 = time.monotonic()
        while self.outstanding:
            self.take()
        for _ in range(self.workers):
            self.submit(blank)
        while self.outstanding:
            self.take()
        # Warm-up frames do not count: the first real frame goes to worker 0 again.
        self.book = OrderBook(self.workers)
        return time.monotonic() - t0

    def close(self) -> None:
        """Ends every worker: asks, waits CLOSE_TIMEOUT_S, then terminates and kills."""
        if self.closed:
            return
        self.closed = True
        for conn in self._conns:
            try:
                conn.send(None)
            except (BrokenPipeError, EOFError, OSError):
                pass
        deadline = time.monotonic() + CLOSE_TIMEOUT_S
        for proc in self._procs:
            proc.join(timeout=max(0.0, deadline - time.monotonic()))
        for proc in self._procs:
            if proc.is_alive():
                proc.terminate()
                proc.join(timeout=1.0)
            if proc.is_alive():
                proc.kill()
                proc.join(timeout=1.0)
        for conn in self._conns:
            conn.close()
        self.book.clear()

    def __enter__(self) -> 'DetectorPool':
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def build_detector(workers: int = 1, should_stop: Optional[Callable[[], bool]] = None,
                   **settings: Any) -> Union[LandmarkDetector, 'DetectorPool']:
    """A LandmarkDetector (one worker: in this process) or a DetectorPool of ``workers``.

    Args:
        workers: MIN_WORKERS..MAX_WORKERS.
        should_stop: for a pool, polled while its workers start (see DetectorPool).
        settings: LandmarkDetector's keyword arguments (solution, parts, ...).

    Raises:
        WorkerCountError, PerceptionError: on a bad setting (checked before any worker starts).
        WorkerError, StartCancelled: as DetectorPool.
    """
    workers = check_worker_count(workers)
    layout = detector_layout(settings.get('solution', 'holistic'), settings.get('parts', DEFAULT_PARTS),
                             min_detection_confidence=settings.get('min_detection_confidence', 0.5),
                             min_tracking_confidence=settings.get('min_tracking_confidence', 0.5))
    if workers == 1:
        return LandmarkDetector(**settings)
    return DetectorPool(LandmarkDetector, settings, workers, layout=layout, should_stop=should_stop)
