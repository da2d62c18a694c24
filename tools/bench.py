#!/usr/bin/env python3
"""``make bench``: the whole pipeline against raw MediaPipe and the report's way.

Every figure is measured side by side in one run (the machine is shared; absolute
numbers move with the load) and reported as a ratio or a distribution (median, p95):

1. publisher frames/s against raw ``Holistic/Hands/Pose.process()`` on the same 640x480
   frames (tools/bench_ros.py, real publisher node under a roscore of its own);
2. latency from a frame's capture stamp to H_Topic, to gesture and to the Twist leaving
   robot control, with 0, 1, 2 and 4 extra H_Topic consumers;
3. frames at 60 frames/s, above inference: latency over time and frames dropped;
4. CSV logger against open-append-close per message (tools/bench_logger.py);
5. detector cost per frame for the four algorithms (tools/bench_detector.py);
6. training time of the four pipelines against rows and feature sets (capped);
7. operator (multi-person) tracking per frame against the single-person publisher's
   Holistic on the same frames, with 1, 2 and 3 people (sk_tracking/bench/people.py).
8. the publisher with 1 and 2 MediaPipe worker processes, throughput and latency as shares
   of the same run's raw inference (tools/bench_workers.py);
9. robot control's stops (gesture timeout, nobody, shutdown) and cmd_vel rate in wall
   time (tools/bench_stops.py): the rostests only bound them generously.

    python tools/bench.py [--quick] [--out results/bench] [--only throughput,latency,...]

Writes ``summary.md`` (tables), ``summary.txt`` (short, with the machine), ``results.json``
and PNG plots into ``--out``. ``--quick`` uses tiny sizes (the smoke test).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, 'tools'))

from sk_tracking.bench import report  # noqa: E402
from sk_tracking.bench.media import load_frames  # noqa: E402
from sk_tracking.bench.stats import summarize  # noqa: E402
from sk_tracking.bench.training_grid import run_grid  # noqa: E402

SECTIONS = ('throughput', 'latency', 'workers', 'overload', 'logger', 'detector', 'training', 'people', 'stops')
DEFAULT_VIDEO = os.path.join(os.environ.get('SK_TRACKING_MEDIA', os.path.join(ROOT, '.cache', 'media')),
                             'sports2d_demo.mp4')
# sports2d_demo.mp4: the person walks in at about frame 60, and from frame 100 on for 25
# frames MediaPipe finds them even without tracking (static_image_mode), which the
# latency run needs when the person reappears after blank frames.
DEFAULT_START_FRAME = 100
LATENCY_GOAL_MS = 15.0
THROUGHPUT_GOAL = 0.9

FULL = dict(frames=120, solutions=('holistic', 'hands', 'pose'), rounds=4, consumers=(0, 1, 2, 4), latency_fps=15.0, latency_s=20.0, overload_fps=60.0,
            overload_s=20.0, warmup_s=4.0, logger_messages=20000, detector_rows=2000, detector_frames=300,
            grid_rows=(1000, 5000, 20000), grid_cap_s=150.0, people_repeats=30, stops_trials=10,
            workers=(1, 2), workers_rounds=3)
QUICK = dict(frames=14, solutions=('holistic',), rounds=1, consumers=(1,), latency_fps=10.0, latency_s=3.0, overload_fps=30.0,
             overload_s=2.0, warmup_s=3.0, logger_messages=50, detector_rows=60, detector_frames=5,
             grid_rows=(40,), grid_cap_s=60.0, people_repeats=3, stops_trials=1,
             workers=(1, 2), workers_rounds=1)


def run_tool(argv):
    """Runs one of the existing benchmark tools with --json and returns its report."""
    out = subprocess.run([sys.executable] + argv + ['--json'], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def ros_sections(sections, sizes, video, start_frame, out_dir, results, progress):
    import bench_ros
    frames = load_frames(video, sizes['frames'], start_frame=start_frame)
    with tempfile.TemporaryDirectory(prefix='sk_bench_') as tmp:
        with bench_ros.Master(os.path.join(tmp, 'ros')) as master:
            probe = bench_ros.init_probe_node()
            if 'throughput' in sections:
                results['throughput'] = bench_ros.measure_throughput(
                    master, probe, frames, solutions=sizes['solutions'], rounds=sizes['rounds'], warmup=min(10, len(frames) // 3),
                    tmp_dir=tmp, progress=progress)
            if 'latency' in sections or 'overload' in sections or 'workers' in sections:
                os.makedirs(os.path.join(master.log_dir, 'data'), exist_ok=True)
                bench_ros._latency_bundle(os.path.join(master.log_dir, 'data'), frames, progress)
            if 'latency' in sections:
                results['latency'] = bench_ros.measure_latency(
                    master, probe, video, sizes['frames'], start_frame, consumer_counts=sizes['consumers'],
                    fps=sizes['latency_fps'], duration_s=sizes['latency_s'], warmup_s=sizes['warmup_s'],
                    progress=progress)
            if 'workers' in sections:
                import bench_workers
                results['workers'] = bench_workers.measure(
                    master, probe, frames, video, start_frame, counts=sizes['workers'], rounds=sizes['workers_rounds'],
                    fps=sizes['latency_fps'], duration_s=sizes['latency_s'], warmup_s=sizes['warmup_s'], tmp_dir=tmp,
                    progress=progress)
            if 'overload' in sections:
                results['overload'] = bench_ros.measure_overload(
                    master, probe, video, sizes['frames'], start_frame, fps=sizes['overload_fps'],
                    duration_s=sizes['overload_s'], warmup_s=sizes['warmup_s'], progress=progress)
            import rospy
            rospy.signal_shutdown('benchmark done')
        logs = os.path.join(out_dir, 'logs')
        os.makedirs(logs, exist_ok=True)
        for name in os.listdir(os.path.join(tmp, 'ros')):
            if name.endswith('.log'):
                os.replace(os.path.join(tmp, 'ros', name), os.path.join(logs, name))


def fmt(value, digits=1):
    return '-' if value is None else ('%.*f' % (digits, value))


def latency_goal(results):
    """(raw holistic inference p95 ms, goal ms) from the throughput section, or (None, None)."""
    for row in results.get('throughput', []):
        if row['solution'] == 'holistic':
            raw_p95 = summarize(row['raw_frame_ms']).p95
            return raw_p95, raw_p95 + LATENCY_GOAL_MS
    return None, None


def write_reports(results, out_dir):
    """summary.md, summary.txt and the plots from the results dict."""
    md = ['# sk_tracking benchmarks', '', 'Machine: ' + report.machine_line(results['machine']), '']
    txt = ['sk_tracking benchmarks (make bench), ' + report.machine_line(results['machine'])]
    if 'throughput' in results:
        rows = results['throughput']
        md += ['## Publisher throughput against raw MediaPipe (640x480, same frames, %d rounds alternated)'
               % len(rows[0]['ratio_rounds']), '',
               report.markdown_table(
                   ['solution', 'raw frames/s', 'publisher frames/s', 'ratio (median of rounds)',
                    'raw inference ms p50 / p95', 'goal >= %.1f' % THROUGHPUT_GOAL],
                   [[r['solution'], fmt(r['raw_fps']), fmt(r['publisher_fps']), fmt(r['ratio'], 2),
                     '%s / %s' % (fmt(summarize(r['raw_frame_ms']).median), fmt(summarize(r['raw_frame_ms']).p95)),
                     'yes' if r['ratio'] >= THROUGHPUT_GOAL else 'NO'] for r in rows]), '']
        txt.append('publisher/raw frames/s ratio: ' + ', '.join(
            '%s %.2f (%.1f vs %.1f)' % (r['solution'], r['ratio'], r['publisher_fps'], r['raw_fps']) for r in rows))
        report.plot_throughput(os.path.join(out_dir, 'throughput.png'), rows)
    raw_p95, goal_ms = latency_goal(results)
    if 'latency' in results:
        runs = results['latency']
        table = []
        for run in runs:
            for stage, values in run['samples_ms'].items():
                s = summarize(values) if values else None
                table.append([run['consumers'], stage, s.n if s else 0, fmt(s.median if s else None),
                              fmt(s.p95 if s else None),
                              '-' if goal_ms is None or s is None or stage != 'change -> Twist'
                              else ('yes' if s.p95 <= goal_ms else 'NO')])
        md += ['## End-to-end latency (frames at %.0f frames/s, person/blank alternating)' % runs[0]['fps'], '',
               'Frame capture stamp to arrival on H_Topic and gesture (every frame), and from the first '
               'frame of a change (person appears / leaves) to the first Twist on cmd_vel that reflects '
               'it. Raw holistic inference p95 in the same run: %s ms; goal: change -> Twist p95 <= %s ms.'
               % (fmt(raw_p95), fmt(goal_ms)), '',
               report.markdown_table(['extra consumers', 'stage', 'n', 'p50 ms', 'p95 ms', 'goal'], table), '',
               report.markdown_table(['extra consumers', 'frames sent', 'dropped', 'changes', 'missed'],
                                     [[r['consumers'], r['frames_sent'], r['frames_dropped'], r['changes'],
                                       r['changes_missed']] for r in runs]), '']
        for run in runs:
            twist = run['samples_ms']['change -> Twist']
            hol = run['samples_ms']['frame -> H_Topic']
            txt.append('latency, %d extra consumers: frame -> H_Topic p50 %s p95 %s ms; change -> Twist p50 %s '
                       'p95 %s ms (raw inference p95 %s ms)' % (
                           run['consumers'], fmt(summarize(hol).median if hol else None),
                           fmt(summarize(hol).p95 if hol else None),
                           fmt(summarize(twist).median if twist else None),
                           fmt(summarize(twist).p95 if twist else None), fmt(raw_p95)))
        report.plot_latency_boxes(os.path.join(out_dir, 'latency.png'), runs, raw_p95)
    if 'workers' in results:
        import bench_workers
        workers_md, workers_txt = bench_workers.report_lines(results['workers'], fmt)
        md += workers_md
        txt += workers_txt
    if 'overload' in results:
        o = results['overload']
        from sk_tracking.bench.stats import slope_per_s
        lat = o['latency_ms']
        half = len(lat) // 2
        first, second = (summarize(lat[:half]), summarize(lat[half:])) if half >= 1 else (None, None)
        slope = slope_per_s(o['times_s'], lat) if len(lat) >= 2 else None
        md += ['## Frames faster than inference (%.0f frames/s on an image topic)' % o['fps'], '',
               report.markdown_table(
                   ['frames sent', 'published', 'dropped stale', 'latency p50 / p95 ms, first half',
                    'second half', 'slope ms per s'],
                   [[o['frames_sent'], o['frames_published'], o['frames_dropped'],
                     '%s / %s' % (fmt(first.median if first else None), fmt(first.p95 if first else None)),
                     '%s / %s' % (fmt(second.median if second else None), fmt(second.p95 if second else None)),
                     fmt(slope, 2)]]), '']
        txt.append('at %.0f frames/s in: %d of %d frames dropped as stale, latency p50 %s ms first half, %s ms '
                   'second half (slope %s ms/s)' % (o['fps'], o['frames_dropped'], o['frames_sent'],
                                                    fmt(first.median if first else None),
                                                    fmt(second.median if second else None), fmt(slope, 2)))
        report.plot_latency_over_time(os.path.join(out_dir, 'overload.png'), o['times_s'], lat,
                                      'Latency at %.0f frames/s input (publisher drops stale frames)' % o['fps'])
    if 'logger' in results:
        lg = results['logger']
        md += ['## CSV logger against open-append-close per message', '',
               report.markdown_table(['writer', 'messages', 'messages/s', 'lost'],
                                     [['DatasetWriter (buffered)', lg['buffered']['messages'],
                                       fmt(lg['buffered']['messages_per_s'], 0), lg['buffered']['lost']],
                                      ['open-append-close', lg['open_append_close']['messages'],
                                       fmt(lg['open_append_close']['messages_per_s'], 0),
                                       lg['open_append_close']['lost']]]),
               '', 'ratio: %.1fx (%d values per row)' % (lg['speedup'], lg['values_per_row']), '']
        txt.append('CSV logger: %.1fx open-append-close per message' % lg['speedup'])
    if 'detector' in results:
        d = results['detector']
        md += ['## Detector cost per frame (%d rows x %d values, %d classes)' % (d['rows'], d['values'], d['classes']),
               '', report.markdown_table(['algorithm', 'ms per frame', 'share of a %.0f ms Holistic frame'
                                          % d['holistic_frame_ms']],
                                         [[k, fmt(a['frame_ms'], 3), '%.1f%%' % (100 * a['share_of_holistic_frame'])]
                                          for k, a in d['algorithms'].items()]), '']
        txt.append('detector ms per frame: ' + ', '.join('%s %.3f' % (k, a['frame_ms'])
                                                         for k, a in d['algorithms'].items()))
        if 'demo' in d:
            demo = d['demo']
            md += ["### The demo's model against the demo's own inference (Pose on its crop, same run)", '',
                   report.markdown_table(['algorithm', 'accuracy', 'ms per frame', 'share of Pose (%.1f ms)'
                                          % demo['pose_inference_ms'], 'kept'],
                                         [[k, fmt(a['accuracy'], 3), fmt(a['frame_ms'], 3),
                                           '%.1f%%' % (100 * a['share_of_inference']),
                                           'yes' if k == demo['chosen'] else '']
                                          for k, a in demo['algorithms'].items()]),
                   '', 'kept: %s' % demo['reason'], '']
            txt.append("demo's detector (%s): %.1f%% of Pose on its crop (%.1f ms), %s 5%%" % (
                demo['chosen'], 100 * demo['chosen_share_of_inference'], demo['pose_inference_ms'],
                'within' if demo['within_budget'] else 'NOT within'))
    if 'training' in results:
        cells = results['training']['cells']
        md += ['## Training time (fit seconds) against rows and features', '',
               'Cells whose cost, extrapolated linearly in rows x values from the largest cell measured for '
               'the same algorithm, exceeds %.0f s are skipped (estimate shown).' % results['training']['cap_s'], '',
               report.markdown_table(['features (values)', 'rows', 'algorithm', 'fit s'],
                                     [['%s (%d)' % (c['features'], c['values']), c['rows'], c['algorithm'],
                                       fmt(c['fit_s'], 2) if c['fit_s'] is not None
                                       else 'skipped (est. %.0f s)' % c['estimate_s']] for c in cells]), '']
        skipped = [c for c in cells if c['fit_s'] is None]
        txt.append('training: %d cells fitted in %.0f s, %d skipped over the %.0f s cap%s' % (
            len(cells) - len(skipped), sum(c['fit_s'] for c in cells if c['fit_s'] is not None), len(skipped),
            results['training']['cap_s'], (' (' + ', '.join('%s %s %d rows' % (c['algorithm'], c['features'], c['rows'])
                                                          for c in skipped) + ')') if skipped else ''))
        report.plot_training(os.path.join(out_dir, 'training.png'), cells)
    if 'stops' in results:
        st = results['stops']
        names = {'rate_hz': 'cmd_vel rate while GO holds (Hz)', 'gap_ms': 'gap between cmd_vel messages (ms)',
                 'watchdog_s': 'last gesture -> zero Twist (s)', 'nobody_s': 'first empty gesture -> zero Twist (s)',
                 'shutdown_s': 'SIGINT -> zero Twist (s)'}
        rows = [[names[k], v['n'], fmt(v['median'], 3), fmt(v['p95'], 3), fmt(v['maximum'], 3)]
                for k, v in st['summary'].items() if v]
        md += ['## Robot control stops and rate (%d trials, timeout %.2f s, %.0f Hz, gestures at %.0f Hz)'
               % (st['trials'], st['timeout_s'], st['rate_hz_set'], st['gesture_hz']), '',
               report.markdown_table(['figure', 'n', 'median', 'p95', 'max'], rows), '',
               'missed: %s' % ('; '.join(st['missed']) or 'none'), '']
        figures = st['summary']
        txt.append('robot control: %s Hz on cmd_vel; zero Twist after timeout %s s, nobody %s s, SIGINT %s s '
                   '(medians; missed %d)' % tuple([fmt(figures[k]['median'] if figures[k] else None, 3) for k in
                                                  ('rate_hz', 'watchdog_s', 'nobody_s', 'shutdown_s')]
                                                 + [len(st['missed'])]))
    if 'people' in results:
        from sk_tracking.bench import people as bench_people
        people_md, people_txt = bench_people.report_lines(results['people'], fmt)
        md += people_md
        txt.append(people_txt)
    md.append('Total benchmark time: %.0f s' % results['elapsed_s'])
    with open(os.path.join(out_dir, 'summary.md'), 'w') as f:
        f.write('\n'.join(md) + '\n')
    with open(os.path.join(out_dir, 'summary.txt'), 'w') as f:
        f.write('\n'.join(txt) + '\n')


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--quick', action='store_true', help='tiny sizes (smoke test)')
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'bench'))
    parser.add_argument('--only', default=','.join(SECTIONS), help='comma list of ' + ', '.join(SECTIONS))
    parser.add_argument('--video', default=DEFAULT_VIDEO, help='real video for the frames (resized to 640x480)')
    parser.add_argument('--start-frame', type=int, default=DEFAULT_START_FRAME,
                        help='first frame used (see DEFAULT_START_FRAME)')
    args = parser.parse_args(argv)
    sections = [s.strip() for s in args.only.split(',') if s.strip()]
    unknown = [s for s in sections if s not in SECTIONS]
    if unknown:
        parser.error('unknown section %s: choose from %s' % (', '.join(unknown), ', '.join(SECTIONS)))
    sizes = QUICK if args.quick else FULL
    os.makedirs(args.out, exist_ok=True)
    t0 = time.monotonic()
    results = {'machine': report.machine_info(), 'sizes': {k: list(v) if isinstance(v, tuple) else v
                                                            for k, v in sizes.items()},
               'video': os.path.basename(args.video), 'start_frame': args.start_frame}

    def progress(line):
        print('[%5.0f s] %s' % (time.monotonic() - t0, line), flush=True)

    if any(s in sections for s in ('throughput', 'latency', 'workers', 'overload')):
        ros_sections(sections, sizes, args.video, args.start_frame, args.out, results, progress)
    if 'logger' in sections:
        results['logger'] = run_tool([os.path.join(ROOT, 'tools', 'bench_logger.py'), '-n',
                                      str(sizes['logger_messages']), '--min-rate', '0'])
        progress('logger: %.1fx open-append-close' % results['logger']['speedup'])
    if 'detector' in sections:
        extra = [] if not args.quick else ['--set', 'rf.n_estimators=3', '--set', 'gb.n_estimators=3',
                                           '--classes', '3']
        # The demo's case (record the demo's frames, train, Pose on its crop) only in a full run.
        extra += [] if args.quick else ['--demo']
        results['detector'] = run_tool([os.path.join(ROOT, 'tools', 'bench_detector.py'), '--rows',
                                        str(sizes['detector_rows']), '--frames', str(sizes['detector_frames'])]
                                       + extra)
        progress('detector: ' + ', '.join('%s %.3f ms' % (k, a['frame_ms'])
                                          for k, a in results['detector']['algorithms'].items()))
    if 'training' in sections:
        params = {'rf': {'n_estimators': 3}, 'gb': {'n_estimators': 3}} if args.quick else None
        results['training'] = {'cap_s': sizes['grid_cap_s'],
                               'cells': run_grid(rows=sizes['grid_rows'], cap_s=sizes['grid_cap_s'],
                                                 params=params, progress=progress)}
    if 'people' in sections:
        import cv2
        from sk_tracking.bench import people as bench_people
        photo = os.path.join(os.path.dirname(DEFAULT_VIDEO), 'astronaut.png')
        results['people'] = bench_people.measure(cv2.imread(photo), repeats=sizes['people_repeats'])
        progress('people: ' + ', '.join('%d: %.2fx' % (r['people'], r['nobody_ratio']) for r in results['people']['rows']))
    if 'stops' in sections:
        results['stops'] = run_tool([os.path.join(ROOT, 'tools', 'bench_stops.py'), '--trials',
                                     str(sizes['stops_trials'])])
        progress('stops: ' + ', '.join('%s median %.3f' % (k, v['median'])
                                       for k, v in results['stops']['summary'].items() if v))
    results['elapsed_s'] = time.monotonic() - t0
    with open(os.path.join(args.out, 'results.json'), 'w') as f:
        json.dump(results, f, indent=1)
    write_reports(results, args.out)
    progress('wrote %s' % ', '.join(sorted(n for n in os.listdir(args.out) if not n.startswith('logs'))))
    return 0


if __name__ == '__main__':
    sys.exit(main())
