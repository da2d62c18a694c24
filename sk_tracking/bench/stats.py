"""Statistics for the benchmarks: percentiles, rates, ratios, summaries, transitions.

Plain Python and numpy, no ROS, so that the numbers ``make bench`` prints can be checked
by unit tests.
"""

import collections
import math

import numpy as np

from sk_tracking.core.errors import DataError


class BenchStatsError(DataError):
    """Raised when a statistic is asked of data that cannot give it (empty, too short)."""


def percentile(values, q):
    """The q-th percentile, linear between closest ranks (``numpy.percentile``'s default).

    Args:
        values: a non-empty sequence of numbers.
        q: percentile in [0, 100].

    Raises:
        BenchStatsError: on no values or q outside [0, 100].
    """
    data = np.asarray([float(v) for v in values])
    if not data.size:
        raise BenchStatsError('percentile of no values')
    if not 0.0 <= q <= 100.0:
        raise BenchStatsError('percentile q must be within [0, 100], got %r' % (q,))
    return float(np.percentile(data, q))


Summary = collections.namedtuple('Summary', ['n', 'median', 'p95', 'mean', 'minimum', 'maximum'])
Summary.__doc__ = """A distribution in six numbers (same unit as the values)."""


def summarize(values):
    """A :class:`Summary` of a non-empty sequence.

    Raises:
        BenchStatsError: on no values.
    """
    data = [float(v) for v in values]
    if not data:
        raise BenchStatsError('summary of no values')
    return Summary(len(data), percentile(data, 50), percentile(data, 95), sum(data) / len(data),
                   min(data), max(data))


def ratio(numerator, denominator):
    """numerator / denominator.

    Raises:
        BenchStatsError: when the denominator is not positive (a rate of zero means the
            measurement failed; a ratio against it would hide that).
    """
    if not denominator > 0:
        raise BenchStatsError('ratio against a non-positive denominator %r' % (denominator,))
    return float(numerator) / float(denominator)


def rate_per_s(times_s, counts=None):
    """Events per second between the first and the last event.

    Args:
        times_s: event times in seconds, increasing.
        counts: optional sequence numbers of the events (e.g. message ``header.seq``), so
            that events lost between the first and the last still count: the rate is then
            ``(counts[-1] - counts[0]) / (times_s[-1] - times_s[0])``.

    Raises:
        BenchStatsError: with fewer than two events or no time between them.
    """
    times_s = list(times_s)
    if len(times_s) < 2:
        raise BenchStatsError('a rate needs at least two events, got %d' % len(times_s))
    span_s = times_s[-1] - times_s[0]
    if not span_s > 0:
        raise BenchStatsError('a rate needs events spread in time, span %r s' % (span_s,))
    intervals = len(times_s) - 1 if counts is None else counts[-1] - counts[0]
    return intervals / span_s


def slope_per_s(times_s, values):
    """Least-squares slope of values against time (value units per second).

    Raises:
        BenchStatsError: with fewer than two points or all at one time.
    """
    t = np.asarray(times_s, dtype=float)
    v = np.asarray(values, dtype=float)
    if len(t) < 2 or len(t) != len(v):
        raise BenchStatsError('a slope needs at least two (time, value) points')
    if np.ptp(t) == 0:
        raise BenchStatsError('a slope needs points at different times')
    return float(np.polyfit(t, v, 1)[0])


def transition_latencies(changes, observations, matches):
    """Delay from each input change to the first output that reflects it.

    Args:
        changes: (time_s, state) of every input change, in time order (e.g. the capture
            stamp of the first frame with a person after blank frames, state 'person').
        observations: (time_s, value) of every output, in time order (e.g. each Twist as
            it arrived).
        matches: callable(state, value) -> True when ``value`` reflects ``state``.

    Returns:
        (latencies_s, missed): one latency per change that an output reflected before
        the next change, and how many changes no output reflected in time.
    """
    latencies, missed = [], 0
    j = 0
    for i, (t_change, state) in enumerate(changes):
        t_next = changes[i + 1][0] if i + 1 < len(changes) else math.inf
        while j < len(observations) and observations[j][0] < t_change:
            j += 1
        k = j
        found = None
        while k < len(observations) and observations[k][0] < t_next:
            if matches(state, observations[k][1]):
                found = observations[k][0]
                break
            k += 1
        if found is None:
            missed += 1
        else:
            latencies.append(found - t_change)
    return latencies, missed


def estimate_cost_s(measured, size):
    """Extrapolates a cost linear in size from the largest measured point.

    Training time of these pipelines grows about linearly in rows x values (gradient
    boosting, forests and logistic regression alike, at fixed settings); the estimate
    decides which cells of the training grid are too slow to run.

    Args:
        measured: list of (size, seconds) already measured.
        size: the size to estimate.

    Returns:
        estimated seconds, or 0.0 when nothing was measured yet.
    """
    if not measured:
        return 0.0
    ref_size, ref_s = max(measured)
    return ref_s * float(size) / float(ref_size)
