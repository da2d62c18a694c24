"""The benchmark's statistics (sk_tracking.bench.stats) and report helpers, checked by hand."""

import numpy as np
import pytest

from sk_tracking.bench import report
from sk_tracking.bench.stats import (BenchStatsError, estimate_cost_s, percentile, rate_per_s, ratio,
                                     slope_per_s, summarize, transition_latencies)
from sk_tracking.bench.training_grid import run_grid


def test_percentile_interpolates_between_closest_ranks():
    assert percentile([4, 1, 3, 2], 50) == 2.5
    assert percentile([1, 2, 3, 4], 95) == pytest.approx(3.85)
    assert percentile([1, 2, 3, 4], 0) == 1 and percentile([1, 2, 3, 4], 100) == 4
    assert percentile([7], 95) == 7


def test_percentile_agrees_with_numpy_on_random_data():
    values = np.random.default_rng(3).exponential(20.0, 501)
    for q in (5, 25, 50, 90, 95, 99):
        assert percentile(values, q) == pytest.approx(np.percentile(values, q))


def test_percentile_refuses_no_values_and_bad_q():
    with pytest.raises(BenchStatsError, match='no values'):
        percentile([], 50)
    with pytest.raises(BenchStatsError, match=r'within \[0, 100\]'):
        percentile([1.0], 101)


def test_summary_has_median_p95_mean_and_range():
    s = summarize(range(1, 101))
    assert (s.n, s.median, s.minimum, s.maximum, s.mean) == (100, 50.5, 1, 100, 50.5)
    assert s.p95 == pytest.approx(95.05)
    with pytest.raises(BenchStatsError):
        summarize([])


def test_ratio_and_its_guard_against_a_failed_denominator():
    assert ratio(27.0, 30.0) == pytest.approx(0.9)
    for bad in (0, -1.0):
        with pytest.raises(BenchStatsError, match='non-positive'):
            ratio(1.0, bad)


def test_rate_counts_intervals_between_first_and_last_event():
    assert rate_per_s([10.0, 10.5, 11.0, 12.0]) == pytest.approx(1.5)
    # With sequence numbers, events lost in between still count.
    assert rate_per_s([10.0, 11.0, 12.0], counts=[1, 12, 21]) == pytest.approx(10.0)
    with pytest.raises(BenchStatsError, match='two events'):
        rate_per_s([1.0])
    with pytest.raises(BenchStatsError, match='spread in time'):
        rate_per_s([1.0, 1.0])


def test_slope_of_a_line_and_of_a_flat_series():
    t = np.arange(20.0)
    assert slope_per_s(t, 3.0 * t + 5.0) == pytest.approx(3.0)
    assert slope_per_s(t, np.full(20, 40.0)) == pytest.approx(0.0)
    with pytest.raises(BenchStatsError):
        slope_per_s([1.0, 1.0], [2.0, 3.0])


def test_transition_latency_is_the_first_matching_output_after_each_change():
    changes = [(1.0, 'on'), (2.0, 'off'), (3.0, 'on')]
    outputs = [(0.5, 0), (1.04, 0), (1.06, 1), (1.5, 1), (2.02, 0), (3.5, 0)]
    latencies, missed = transition_latencies(changes, outputs, lambda state, v: v == (1 if state == 'on' else 0))
    assert latencies == pytest.approx([0.06, 0.02])
    assert missed == 1  # the last 'on' never showed before the end


def test_transition_does_not_credit_an_output_after_the_next_change():
    changes = [(1.0, 'on'), (2.0, 'off')]
    outputs = [(2.5, 1)]
    latencies, missed = transition_latencies(changes, outputs, lambda state, v: v == (1 if state == 'on' else 0))
    assert latencies == [] and missed == 2


def test_cost_estimate_scales_the_largest_measured_cell():
    assert estimate_cost_s([], 1000) == 0.0
    assert estimate_cost_s([(100, 1.0), (400, 2.0)], 1600) == pytest.approx(8.0)


def test_training_grid_skips_cells_estimated_over_the_cap():
    cells = run_grid(rows=(40, 80), feature_sets=(('hands', ('right_hand', 'left_hand')),),
                     algorithms=('rc',), cap_s=0.0)
    assert [(c['rows'], c['fit_s'] is None) for c in cells] == [(40, False), (80, True)]
    assert cells[1]['estimate_s'] == pytest.approx(round(2 * cells[0]['fit_s'], 2), abs=0.01)
    assert cells[0]['values'] == 168


def test_markdown_table_and_its_row_check():
    assert report.markdown_table(['a', 'b'], [[1, 'x']]) == '| a | b |\n|---|---|\n| 1 | x |'
    with pytest.raises(ValueError, match='2 cells'):
        report.markdown_table(['a'], [[1, 2]])


def test_cpu_model_reads_the_first_model_name(tmp_path):
    info = tmp_path / 'cpuinfo'
    info.write_text('processor\t: 0\nmodel name\t: Test CPU @ 2.0GHz\nprocessor\t: 1\nmodel name\t: Other\n')
    assert report.cpu_model(str(info)) == 'Test CPU @ 2.0GHz'
    machine = report.machine_info()
    assert machine['nproc'] >= 1 and 'UTC' in machine['date']
    assert str(machine['nproc']) in report.machine_line(machine)
