"""Writing benchmark results: the machine, Markdown tables and PNG plots (matplotlib Agg)."""

import datetime
import os
import platform

from sk_tracking.core import paths


def cpu_model(cpuinfo_path='/proc/cpuinfo'):
    """The first ``model name`` in /proc/cpuinfo, or platform.processor() without one."""
    try:
        with open(cpuinfo_path) as f:
            for line in f:
                if line.lower().startswith('model name'):
                    return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or 'unknown CPU'


def machine_info():
    """dict with ``nproc``, ``cpu``, ``date`` (UTC, ISO) and ``load_1min`` at the start."""
    try:
        load = os.getloadavg()[0]
    except OSError:
        load = float('nan')
    return {'nproc': os.cpu_count(), 'cpu': cpu_model(),
            'date': datetime.datetime.now(datetime.timezone.utc).strftime('%Y-%m-%d %H:%M UTC'),
            'load_1min': round(load, 2)}


def machine_line(machine):
    """One line naming the machine, for the summary and the README."""
    return '%s cores, %s, %s (load %.2f at start)' % (machine['nproc'], machine['cpu'], machine['date'],
                                                     machine['load_1min'])


def markdown_table(headers, rows):
    """A GitHub Markdown table.

    Args:
        headers: column titles.
        rows: sequences of cells (str() is applied); each as long as ``headers``.

    Raises:
        ValueError: when a row has a different number of cells.
    """
    lines = ['| ' + ' | '.join(str(h) for h in headers) + ' |',
             '|' + '|'.join('---' for _ in headers) + '|']
    for row in rows:
        if len(row) != len(headers):
            raise ValueError('row %r has %d cells, the table %d' % (row, len(row), len(headers)))
        lines.append('| ' + ' | '.join(str(c) for c in row) + ' |')
    return '\n'.join(lines)


def _pyplot():
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    return plt


def plot_throughput(path, rows):
    """Bar chart: raw MediaPipe and publisher frames/s per solution, ratio on top.

    Args:
        rows: list of dicts with ``solution``, ``raw_fps``, ``publisher_fps``, ``ratio``.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 4))
    x = range(len(rows))
    ax.bar([i - 0.2 for i in x], [r['raw_fps'] for r in rows], 0.4, label='raw .process()')
    ax.bar([i + 0.2 for i in x], [r['publisher_fps'] for r in rows], 0.4, label='publisher node (ROS)')
    for i, r in zip(x, rows):
        ax.text(i, max(r['raw_fps'], r['publisher_fps']) * 1.02, 'ratio %.2f' % r['ratio'], ha='center')
    ax.set_xticks(list(x))
    ax.set_xticklabels([r['solution'] for r in rows])
    ax.set_ylabel('frames/s (640x480, median of rounds)')
    ax.set_title('Publisher throughput against raw MediaPipe')
    ax.legend(loc='lower right')
    fig.tight_layout()
    paths.atomic_write_figure(path, fig, dpi=100)
    plt.close(fig)


def plot_latency_boxes(path, runs, raw_inference_ms=None):
    """Box plots of latency per stage and number of extra consumers.

    Args:
        runs: list of dicts with ``consumers`` and ``samples_ms`` (stage -> list of ms).
        raw_inference_ms: drawn as a horizontal line when given.
    """
    plt = _pyplot()
    stages = list(runs[0]['samples_ms']) if runs else []
    fig, axes = plt.subplots(1, max(1, len(stages)), figsize=(4 * max(1, len(stages)), 4), sharey=True)
    if len(stages) <= 1:
        axes = [axes]
    for ax, stage in zip(axes, stages):
        data = [r['samples_ms'][stage] or [float('nan')] for r in runs]
        ax.boxplot(data, whis=(5, 95), showfliers=False)
        ax.set_xticks(range(1, len(runs) + 1))
        ax.set_xticklabels([str(r['consumers']) for r in runs])
        ax.set_xlabel('extra H_Topic consumers')
        ax.set_title(stage)
        if raw_inference_ms is not None:
            ax.axhline(raw_inference_ms, color='grey', linestyle='--', label='raw inference p95')
            ax.axhline(raw_inference_ms + 15, color='red', linestyle=':', label='goal: +15 ms')
    axes[0].set_ylabel('ms from capture stamp (box: p25-p75, whiskers p5-p95)')
    axes[0].legend(loc='upper left', fontsize='small')
    fig.tight_layout()
    paths.atomic_write_figure(path, fig, dpi=100)
    plt.close(fig)


def plot_latency_over_time(path, times_s, latencies_ms, title):
    """Scatter of latency against time since the first frame."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(times_s, latencies_ms, '.', markersize=3)
    ax.set_xlabel('s since the first measured frame')
    ax.set_ylabel('ms, capture stamp -> H_Topic')
    ax.set_ylim(bottom=0)
    ax.set_title(title)
    fig.tight_layout()
    paths.atomic_write_figure(path, fig, dpi=100)
    plt.close(fig)


def plot_training(path, cells):
    """Training time against rows, one panel per feature set, one line per algorithm.

    Args:
        cells: list of dicts with ``features``, ``rows``, ``algorithm`` and ``fit_s``
            (None for a skipped cell, which is not drawn).
    """
    plt = _pyplot()
    feature_sets = list(dict.fromkeys(c['features'] for c in cells))
    fig, axes = plt.subplots(1, max(1, len(feature_sets)), figsize=(4 * max(1, len(feature_sets)), 3.8),
                             sharey=True)
    if len(feature_sets) <= 1:
        axes = [axes]
    for ax, fs in zip(axes, feature_sets):
        for algo in dict.fromkeys(c['algorithm'] for c in cells):
            pts = sorted((c['rows'], c['fit_s']) for c in cells
                         if c['features'] == fs and c['algorithm'] == algo and c['fit_s'] is not None)
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], 'o-', label=algo)
        ax.set_xscale('log')
        ax.set_yscale('log')
        ax.set_xlabel('training rows')
        ax.set_title(fs)
    axes[0].set_ylabel('fit seconds (log)')
    axes[0].legend(fontsize='small')
    fig.tight_layout()
    paths.atomic_write_figure(path, fig, dpi=100)
    plt.close(fig)
