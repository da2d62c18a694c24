#!/usr/bin/env python3
"""Benchmark of robot control's stops and steady rate, through real ROS (make bench).

The rostests prove that robot control stops (on the gesture timeout, when nobody is in
view, on shutdown) and that it publishes at its own rate, with bounds generous enough
for a busy machine. How fast and how steady is measured here instead, in wall time, on
scripts/robot_control.py under a roscore of its own (tools/bench_ros.Master):

- rate: GO gestures arrive at 7 Hz; cmd_vel goes out at robot control's 20 Hz: the
  message rate and the gaps between messages;
- watchdog: the gestures stop; last gesture sent -> first zero Twist (timeout 0.5 s);
- nobody: empty gestures replace GO; first empty gesture sent -> first zero Twist;
- shutdown: SIGINT while GO still flows; signal -> first zero Twist.

Each trial starts a fresh robot control (the shutdown ends it).

    python tools/bench_stops.py [--trials 10] [--json]

Exit status 1 when a stop did not come within 30 s (not with --json).
"""

import argparse
import json
import os
import signal
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, 'tools'))

from bench_ros import Master, script, stop_process  # noqa: E402

from sk_tracking.bench.stats import summarize  # noqa: E402

TIMEOUT_S = 0.5
RATE_HZ = 20.0
GESTURE_HZ = 7.0
HOLD_S = 2.0        # GO held this long for the rate figure (its first 0.5 s not counted)
DEADLINE_S = 30.0   # a stop that has not come by then counts as missed


class Probe:
    """Sends one gesture at GESTURE_HZ from a thread; records (monotonic s, linear.x) of cmd_vel."""

    def __init__(self):
        import rospy
        from geometry_msgs.msg import Twist
        from sk_tracking.msg import Gesture
        self.lock = threading.Lock()
        self.twists = []
        self.gesture = None      # (name, action) or None: nothing sent
        self.sent = []           # (monotonic s, name) of every gesture sent
        self.pub = rospy.Publisher('gesture', Gesture, queue_size=10)
        self.sub = rospy.Subscriber('cmd_vel', Twist, self._on_twist, queue_size=1000)
        self._msg_class = Gesture
        threading.Thread(target=self._loop, daemon=True).start()

    def _on_twist(self, msg):
        with self.lock:
            self.twists.append((time.monotonic(), msg.linear.x))

    def _loop(self):
        import rospy
        while not rospy.is_shutdown():
            with self.lock:
                gesture = self.gesture
            if gesture is not None:
                msg = self._msg_class()
                msg.header.stamp = rospy.Time.now()
                msg.name, msg.action, msg.probability, msg.source = gesture[0], gesture[1], 0.9, 'bench'
                self.pub.publish(msg)
                with self.lock:
                    self.sent.append((time.monotonic(), gesture[0]))
            time.sleep(1.0 / GESTURE_HZ)

    def send(self, name, action):
        with self.lock:
            self.gesture = None if name is None else (name, action)

    def last_sent_s(self):
        with self.lock:
            return self.sent[-1][0] if self.sent else None

    def first_sent_after(self, t0_s, name):
        with self.lock:
            return next((t for t, n in self.sent if t >= t0_s and n == name), None)

    def wait_twist(self, predicate, after_s, timeout_s=DEADLINE_S):
        """Monotonic time of the first Twist after ``after_s`` with predicate(linear.x), or None."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            with self.lock:
                hit = next((t for t, x in self.twists if t > after_s and predicate(x)), None)
            if hit is not None:
                return hit
            time.sleep(0.005)
        return None

    def twist_times(self, start_s, end_s):
        with self.lock:
            return [t for t, _ in self.twists if start_s <= t <= end_s]


def wait_connected(probe, timeout_s=DEADLINE_S):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if probe.pub.get_num_connections() > 0 and probe.sub.get_num_connections() > 0:
            return True
        time.sleep(0.05)
    return False


def moving(x):
    return x > 0


def stopped(x):
    return x == 0.0


def trial(master, probe, index, out):
    """One robot control run: rate, watchdog, nobody, shutdown figures appended to ``out``."""
    proc = master.start('robot_control_%d' % index,
                        [script('robot_control.py'), '__name:=robot_control', '_timeout_s:=%g' % TIMEOUT_S,
                         '_rate_hz:=%g' % RATE_HZ])
    try:
        if not wait_connected(probe):
            out['missed'].append('trial %d: robot control never connected' % index)
            return
        # rate: GO held; count cmd_vel over the hold minus its start.
        t0 = time.monotonic()
        probe.send('GO', 'GO')
        if probe.wait_twist(moving, t0) is None:
            out['missed'].append('trial %d: GO never drove' % index)
            return
        time.sleep(HOLD_S)
        times = probe.twist_times(t0 + 0.5, time.monotonic())
        if len(times) >= 2:
            out['rate_hz'].append((len(times) - 1) / (times[-1] - times[0]))
            out['gap_ms'].extend(1000.0 * (b - a) for a, b in zip(times, times[1:]))
        # watchdog: no more gestures.
        probe.send(None, None)
        time.sleep(1.0 / GESTURE_HZ)  # let the sender thread see it
        last = probe.last_sent_s()
        hit = probe.wait_twist(stopped, last)
        (out['watchdog_s'].append(hit - last) if hit else out['missed'].append('trial %d: watchdog' % index))
        # nobody: GO again, then empty gestures.
        t1 = time.monotonic()
        probe.send('GO', 'GO')
        if probe.wait_twist(moving, t1) is None:
            out['missed'].append('trial %d: GO never drove again' % index)
            return
        t2 = time.monotonic()
        probe.send('', '')
        hit = probe.wait_twist(stopped, t2)
        first = probe.first_sent_after(t2, '')
        (out['nobody_s'].append(hit - first) if hit and first else out['missed'].append('trial %d: nobody' % index))
        # shutdown: GO flowing, then SIGINT (as Ctrl-C).
        t3 = time.monotonic()
        probe.send('GO', 'GO')
        if probe.wait_twist(moving, t3) is None:
            out['missed'].append('trial %d: GO never drove a third time' % index)
            return
        t_sig = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)
        hit = probe.wait_twist(stopped, t_sig)
        (out['shutdown_s'].append(hit - t_sig) if hit else out['missed'].append('trial %d: shutdown' % index))
    finally:
        probe.send(None, None)
        stop_process(proc)


def summary_dict(values):
    return summarize(values)._asdict() if values else None


def measure(trials=10, progress=lambda line: None):
    """Runs ``trials`` trials under a roscore of its own; returns the report dict."""
    out = {'rate_hz': [], 'gap_ms': [], 'watchdog_s': [], 'nobody_s': [], 'shutdown_s': [], 'missed': []}
    with tempfile.TemporaryDirectory(prefix='sk_bench_stops_') as log_dir, Master(log_dir) as master:
        import rospy
        rospy.init_node('bench_stops', disable_signals=True)
        probe = Probe()
        for index in range(trials):
            trial(master, probe, index, out)
            progress('stops: trial %d of %d' % (index + 1, trials))
        rospy.signal_shutdown('bench done')
    return {'trials': trials, 'timeout_s': TIMEOUT_S, 'rate_hz_set': RATE_HZ, 'gesture_hz': GESTURE_HZ,
            'missed': out['missed'],
            'samples': {k: out[k] for k in ('rate_hz', 'watchdog_s', 'nobody_s', 'shutdown_s')},
            'summary': {k: summary_dict(out[k]) for k in ('rate_hz', 'gap_ms', 'watchdog_s', 'nobody_s',
                                                           'shutdown_s')}}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--trials', type=int, default=10)
    parser.add_argument('--json', action='store_true', help='print the report as JSON only')
    args = parser.parse_args(argv)
    if args.trials < 1:
        parser.error('--trials must be >= 1')
    result = measure(args.trials, progress=(lambda line: None) if args.json else print)
    if args.json:  # for tools/bench.py: missed stops are in the report, not the exit status
        print(json.dumps(result))
        return 0
        for key, s in result['summary'].items():
            if s:
                print('%-11s n %3d  median %8.3f  p95 %8.3f  max %8.3f' % (key, s['n'], s['median'], s['p95'],
                                                                         s['maximum']))
    for line in result['missed']:
        print('missed:', line)
    return 1 if result['missed'] else 0


if __name__ == '__main__':
    sys.exit(main())
