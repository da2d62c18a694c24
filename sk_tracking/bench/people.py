"""``make bench`` section ``people``: what multi-person operator tracking costs per frame.

On the same frames, the single-person publisher's work (one Holistic ``process()`` on the
whole frame) is timed against :class:`sk_tracking.people.operator_tracking.OperatorTracker`
(face detection on square tiles, then MediaPipe on one crop), with one, two and three
people in view, both while nobody holds control (a candidate's crop is checked for the
claim gesture, static image mode) and once an operator holds it (the operator's crop,
tracking mode). The frames are real pixels: the registry's astronaut photo, once per
person, on a fixed three-slot canvas so that every count has the same frame size.
"""

import time

import numpy as np

from sk_tracking.bench.stats import summarize

SLOT_PX = 400


def people_frames(photo_bgr, counts=(1, 2, 3)):
    """count -> BGR frame of ``count`` copies of the photo (every other one mirrored) on a
    3-slot canvas, the empty slots grey."""
    import cv2
    person = cv2.resize(photo_bgr, (SLOT_PX, SLOT_PX))
    frames = {}
    for count in counts:
        slots = [cv2.flip(person, 1) if i % 2 else person for i in range(count)]
        slots += [np.full_like(person, 90)] * (3 - count)
        frames[count] = np.ascontiguousarray(np.hstack(slots))
    return frames


def _time_calls(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(1000.0 * (time.perf_counter() - t0))
    return times


def measure(photo_bgr, repeats=30, counts=(1, 2, 3), warmup=3):
    """Runs the comparison; returns a JSON-able dict (medians and p95 in ms, ratios)."""
    from sk_tracking.people.arbiter import OperatorArbiter
    from sk_tracking.people.operator_tracking import OperatorTracker
    from sk_tracking.people.finder import FacePeopleDetector
    from sk_tracking.people.tracker import PeopleTracker
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    parts = ('right_hand', 'left_hand', 'pose')
    rows = []
    frames = people_frames(photo_bgr, counts)
    for count in counts:
        frame = frames[count]
        with LandmarkDetector('holistic', parts) as single:
            for _ in range(warmup):
                single.process(frame)
            single_ms = _time_calls(lambda: single.process(frame), repeats)
        clock = [0.0]

        def step():
            tracker.process(frame)
            clock[0] += 1.0 / 30

        tracker = OperatorTracker(FacePeopleDetector(), PeopleTracker(3, 2.0), OperatorArbiter(),
                                  lambda: LandmarkDetector('holistic', parts),
                                  LandmarkDetector('pose', ('pose',), static_image_mode=True),
                                  clock=lambda: clock[0])
        try:
            for _ in range(warmup):
                step()
            found = sum(p.visible for p in tracker.state.people)
            nobody_ms = _time_calls(step, repeats)
            first = tracker.tracker.tracks[0].id if tracker.tracker.tracks else None
            if first is not None:
                # No photo here shows the claim gesture: hand control over as a claim would.
                tracker.arbiter._claim(first, clock[0])
                for _ in range(warmup):
                    step()
                claimed_ms = _time_calls(step, repeats)
            else:
                claimed_ms = []
        finally:
            tracker.close()
        single_s, nobody_s = summarize(single_ms)._asdict(), summarize(nobody_ms)._asdict()
        claimed_s = summarize(claimed_ms)._asdict() if claimed_ms else None
        rows.append({
            'people': count, 'people_found': found, 'frame': '%dx%d' % (frame.shape[1], frame.shape[0]),
            'single_ms': single_s, 'nobody_ms': nobody_s, 'operator_ms': claimed_s,
            'nobody_ratio': nobody_s['median'] / single_s['median'],
            'operator_ratio': claimed_s['median'] / single_s['median'] if claimed_s else None})
    return {'repeats': repeats, 'rows': rows}


def report_lines(result, fmt):
    """Markdown lines and one summary line for tools/bench.py."""
    from sk_tracking.bench import report
    rows = [[r['people'], r['people_found'], r['frame'], fmt(r['single_ms']['median']),
             fmt(r['nobody_ms']['median']), '%.2fx' % r['nobody_ratio'],
             fmt(r['operator_ms']['median']) if r['operator_ms'] else '-',
             '%.2fx' % r['operator_ratio'] if r['operator_ratio'] else '-'] for r in result['rows']]
    md = ['## Operator tracking cost per frame (%d frames each, median ms)' % result['repeats'], '',
          'Single-person publisher (Holistic on the whole frame) against the operator publisher on the same '
          'frames: nobody in control (faces + one candidate crop, static) and an operator in control '
          '(faces + the operator crop, tracking).', '',
          report.markdown_table(['people', 'found', 'frame', 'single ms', 'nobody ms', 'ratio',
                                 'operator ms', 'ratio'], rows), '']
    txt = 'operator tracking per frame vs single-person: ' + ', '.join(
        '%d people %.2fx/%s' % (r['people'], r['nobody_ratio'],
                                '%.2fx' % r['operator_ratio'] if r['operator_ratio'] else '-')
        for r in result['rows']) + ' (nobody/operator in control)'
    return md, txt
