"""``make bench`` section workers: the publisher with 1 and N MediaPipe workers, side by side.

Every figure is a share of the same run's raw single-graph Holistic inference:

- throughput: rounds alternating raw ``Holistic.process()`` and the publisher with each worker
  count on the same 640x480 frames (as fast as they go); publisher frames/s / raw frames/s;
- latency: frames at 15 frames/s on an image topic (person/blank alternating), frame ->
  H_Topic and change -> Twist p50/p95 per worker count, against raw inference p95;
- transfer: a frame's round trip through a worker less a tiny frame's (pickled numpy).
"""

import os

from sk_tracking.bench.stats import summarize

import bench_ros


def measure(master, probe, frames, video_path, start_frame, counts=(1, 2), rounds=3, fps=15.0, duration_s=20.0,
            warmup_s=4.0, tmp_dir=None, progress=print):
    import cv2
    from sk_tracking.bench.workers import transfer_ms
    video = bench_ros.write_video(os.path.join(tmp_dir, 'bench_workers_640x480.mp4'), frames)
    rgb_frames = [cv2.cvtColor(f, cv2.COLOR_BGR2RGB) for f in frames]
    warmup = min(10, len(frames) // 3)
    raw, raw_ms = [], []
    pub = {n: [] for n in counts}
    for r in range(rounds):
        raw_fps, ms = bench_ros.raw_pass('holistic', rgb_frames, warmup)
        raw.append(raw_fps)
        raw_ms += ms
        line = []
        for n in counts:
            fps_n, _ = bench_ros.publisher_pass(master, probe, 'holistic', video, len(frames), warmup, workers=n)
            pub[n].append(fps_n)
            line.append('%d worker%s %.1f (%.2fx)' % (n, '' if n == 1 else 's', fps_n, fps_n / raw_fps))
        progress('workers round %d: raw %.1f frames/s; publisher %s' % (r + 1, raw_fps, ', '.join(line)))
    raw_p95 = summarize(raw_ms).p95
    throughput = [{'workers': n, 'fps_rounds': pub[n], 'fps': summarize(pub[n]).median,
                   'ratio_rounds': [p / q for p, q in zip(pub[n], raw)],
                   'ratio': summarize([p / q for p, q in zip(pub[n], raw)]).median} for n in counts]
    latency = []
    for n in counts:
        sent, holistic, gestures, twists = bench_ros.latency_run(
            master, probe, video_path, len(frames), start_frame, fps, duration_s, warmup_s, 0.6, 0,
            'workers%d' % n, workers=n)
        fig = bench_ros.latency_figures(sent, holistic, gestures, twists)
        hol, twist = fig['samples_ms']['frame -> H_Topic'], fig['samples_ms']['change -> Twist']
        row = {'workers': n, 'fps': fps, 'samples_ms': fig['samples_ms'], 'frames_sent': fig['frames_sent'],
               'frames_dropped': fig['frames_dropped'],
               'h_topic_p50_ms': summarize(hol).median if hol else None,
               'h_topic_p95_ms': summarize(hol).p95 if hol else None,
               'twist_p95_ms': summarize(twist).p95 if twist else None}
        row['h_topic_p95_share'] = row['h_topic_p95_ms'] / raw_p95 if row['h_topic_p95_ms'] else None
        latency.append(row)
        progress('workers latency, %d worker%s: frame -> H_Topic p50 %.1f p95 %.1f ms (%.2fx raw p95 %.1f ms); '
                 'change -> Twist p95 %s ms' % (n, '' if n == 1 else 's', row['h_topic_p50_ms'] or 0,
                                               row['h_topic_p95_ms'] or 0, row['h_topic_p95_share'] or 0, raw_p95,
                                               '%.1f' % row['twist_p95_ms'] if row['twist_p95_ms'] else '-'))
    transfer = transfer_ms((frames[0].shape[1], frames[0].shape[0]))
    progress('workers transfer: %.2f ms per %dx%d frame (round trip %.2f ms, tiny frame %.2f ms)'
             % (transfer['transfer_ms'], frames[0].shape[1], frames[0].shape[0], transfer['frame_ms'],
                transfer['tiny_ms']))
    return {'raw_fps_rounds': raw, 'raw_fps': summarize(raw).median, 'raw_frame_ms_p50': summarize(raw_ms).median,
            'raw_frame_ms_p95': raw_p95, 'throughput': throughput, 'latency': latency, 'transfer': transfer}


def report_lines(w, fmt):
    """(markdown lines, summary.txt lines) of the section."""
    md = ['## MediaPipe workers: the publisher with 1 and more worker processes (holistic, 640x480)', '',
          'Shares of the same run\'s raw single-graph Holistic: %s frames/s, inference p50 / p95 %s / %s ms. '
          'Goals: 2 workers >= 1.5x raw frames/s; frame -> H_Topic p95 <= 1.3x raw inference p95.'
          % (fmt(w['raw_fps']), fmt(w['raw_frame_ms_p50']), fmt(w['raw_frame_ms_p95'])), '',
          '| workers | publisher frames/s | share of raw (median of rounds) | frame -> H_Topic p50 / p95 ms '
          '| p95 share of raw p95 | change -> Twist p95 ms | frames dropped |',
          '|---|---|---|---|---|---|---|']
    lat = {r['workers']: r for r in w['latency']}
    for t in w['throughput']:
        r = lat.get(t['workers'], {})
        md.append('| %d | %s | %s | %s / %s | %s | %s | %s |' % (
            t['workers'], fmt(t['fps']), fmt(t['ratio'], 2), fmt(r.get('h_topic_p50_ms')),
            fmt(r.get('h_topic_p95_ms')), fmt(r.get('h_topic_p95_share'), 2), fmt(r.get('twist_p95_ms')),
            r.get('frames_dropped', '-')))
    tr = w['transfer']
    md += ['', 'A frame to a worker (pickled numpy through a pipe): %.2f ms for %d bytes.'
           % (tr['transfer_ms'], tr['frame_bytes']), '']
    txt = ['workers: ' + ', '.join('%d: %.2fx raw frames/s, frame -> H_Topic p95 %sx raw p95'
                                   % (t['workers'], t['ratio'], fmt(lat.get(t['workers'], {}).get('h_topic_p95_share'), 2))
                                   for t in w['throughput'])]
    return md, txt
