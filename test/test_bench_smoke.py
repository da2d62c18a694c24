"""Smoke run of ``make bench``'s entry point at tiny sizes, through real ROS.

tools/bench.py --quick starts its own roscore on a free port, runs the real publisher
(video file and image topic), detector and robot control nodes, the logger and detector
tools and a tiny training grid, and writes the tables, summary and plots. The figures
are not judged (the machine is shared); their presence and consistency are.
"""

import json
import os
import subprocess
import sys

import pytest

from sk_tracking.bench.stats import summarize

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


# system: starts programs (ROS, Xvfb, commands): make test only, not make test-fast. The
# timeout is the quick run's own bound (900 s, below) rather than pytest.ini's 300 s: on a
# busy 2-core machine the quick run with the workers section took longer than 300 s.
pytestmark = [pytest.mark.system, pytest.mark.timeout(960)]


@pytest.fixture(scope='module')
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp('bench')
    env = dict(os.environ, MPLBACKEND='Agg', GLOG_minloglevel='2')
    proc = subprocess.run([sys.executable, os.path.join(ROOT, 'tools', 'bench.py'), '--quick', '--out', str(out)],
                          capture_output=True, text=True, timeout=900, env=env)  # generous: a busy machine
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    with open(out / 'results.json') as f:
        return out, json.load(f)


def test_every_section_is_measured_and_written(quick_run):
    out, results = quick_run
    for section in ('throughput', 'latency', 'workers', 'overload', 'logger', 'detector', 'training', 'stops'):
        assert section in results, section
    for png in ('throughput.png', 'latency.png', 'overload.png', 'training.png'):
        assert (out / png).stat().st_size > 1000, png
    md = (out / 'summary.md').read_text()
    assert 'Publisher throughput' in md and 'End-to-end latency' in md and 'Training time' in md
    assert 'MediaPipe workers' in md
    txt = (out / 'summary.txt').read_text()
    assert '%d cores' % os.cpu_count() in txt.splitlines()[0]


def test_throughput_ratio_is_publisher_over_raw_in_the_same_run(quick_run):
    _, results = quick_run
    row = results['throughput'][0]
    assert row['solution'] == 'holistic' and row['raw_fps'] > 0 and row['publisher_fps'] > 0
    assert row['ratio'] == pytest.approx(row['publisher_fps'] / row['raw_fps'])
    assert row['publisher_messages_timed'][0] >= 2


def test_latency_run_went_through_publisher_detector_and_robot_control(quick_run):
    _, results = quick_run
    run = results['latency'][0]
    assert run['consumers'] == 1
    samples = run['samples_ms']
    assert samples['frame -> H_Topic'] and samples['frame -> gesture']
    assert samples['change -> Twist'], 'no person/blank change reached cmd_vel'
    # A Twist cannot leave before the frame that caused it, nor a gesture before its landmarks.
    assert min(samples['change -> Twist']) > 0
    assert summarize(samples['frame -> H_Topic']).median > 0
    assert run['changes'] >= run['changes_missed'] + len(samples['change -> Twist'])


def test_overload_counts_what_was_dropped(quick_run):
    _, results = quick_run
    o = results['overload']
    assert 0 < o['frames_published'] <= o['frames_sent']
    assert o['frames_dropped'] == o['frames_sent'] - o['frames_published']
    assert len(o['times_s']) == len(o['latency_ms']) > 0


def test_logger_detector_and_training_reuse_the_existing_tools(quick_run):
    _, results = quick_run
    assert results['logger']['buffered']['lost'] == 0
    assert set(results['detector']['algorithms']) == {'lr', 'rc', 'rf', 'gb'}
    cells = results['training']['cells']
    assert {c['features'] for c in cells} == {'hands', 'hands+pose', 'hands+pose+face'}
    assert {c['algorithm'] for c in cells} == {'lr', 'rc', 'rf', 'gb'}


def test_stops_are_timed_in_wall_time_by_the_bench_not_the_rostests(quick_run):
    out, results = quick_run
    stops = results['stops']
    assert stops['missed'] == [], stops['missed']
    for key in ('watchdog_s', 'nobody_s', 'shutdown_s', 'rate_hz'):
        assert len(stops['samples'][key]) == stops['trials'], key
    # Load only delays a stop: the watchdog's can never come before its timeout.
    assert min(stops['samples']['watchdog_s']) >= stops['timeout_s'] - 0.06
    assert all(v > 0 for v in stops['samples']['rate_hz'])
    assert 'Robot control stops and rate' in (out / 'summary.md').read_text()


def test_workers_section_measures_one_and_two_workers_against_raw(quick_run):
    _, results = quick_run
    w = results['workers']
    assert [t['workers'] for t in w['throughput']] == [1, 2]
    for t in w['throughput']:
        assert t['fps'] > 0 and t['ratio'] == pytest.approx(t['fps_rounds'][0] / w['raw_fps_rounds'][0])
    assert [r['workers'] for r in w['latency']] == [1, 2]
    assert all(r['samples_ms']['frame -> H_Topic'] for r in w['latency'])
    assert 0 < w['transfer']['transfer_ms'] < w['raw_frame_ms_p50']
