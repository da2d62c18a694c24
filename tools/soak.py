#!/usr/bin/env python3
"""Soak: the landmark chain at 30 frames/s for 10 minutes; memory must stay flat, no backlog.

Starts its own ROS master (a free port), then the landmark replay (labelled frames, the
publisher's stand-in), the detector, robot control and the CSV logger, each its own
process. Every ``--sample-s`` seconds it records each node's resident memory (VmRSS
from /proc) and the age of the newest gesture (now - the frame's stamp, which the
detector copies): a queue building up anywhere shows as a growing age.

Pass: every node's RSS grows by less than ``--max-growth-mb`` between the sample after
the warm-up and the last one, the gesture age stays under ``--max-age-s`` at the 95th
percentile, and the gesture count keeps up with the frames sent (>= 95 %). Writes the
samples and the verdict as JSON (``--out``, default results/soak.json); exit 1 on fail.

    source env.sh && python tools/soak.py --duration-s 600
"""

import argparse
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'test'))


def free_port():
    with socket.socket() as s:
        s.bind(('127.0.0.1', 0))
        return s.getsockname()[1]


def rss_mb(pid):
    try:
        with open('/proc/%d/status' % pid) as f:
            for line in f:
                if line.startswith('VmRSS:'):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--duration-s', type=float, default=600.0)
    parser.add_argument('--rate-hz', type=float, default=30.0)
    parser.add_argument('--sample-s', type=float, default=10.0)
    parser.add_argument('--warmup-s', type=float, default=60.0)
    parser.add_argument('--max-growth-mb', type=float, default=10.0)
    parser.add_argument('--max-age-s', type=float, default=0.2)
    parser.add_argument('--out', default=os.path.join(ROOT, 'results', 'soak.json'))
    args = parser.parse_args(argv)

    work = tempfile.mkdtemp(prefix='sk_soak_')
    port = free_port()
    os.environ['ROS_MASTER_URI'] = 'http://127.0.0.1:%d' % port
    os.environ.setdefault('ROS_HOME', os.path.join(work, 'ros_home'))
    core = subprocess.Popen(['roscore', '-p', str(port)], stdout=open(os.path.join(work, 'roscore.log'), 'w'),
                            stderr=subprocess.STDOUT)
    nodes = []
    try:
        import rospy
        from faults_replay_node import Node, detector_args, train_bundle, wait_until
        from sk_tracking.msg import Gesture
        actions = train_bundle(work)
        here = os.path.join(ROOT, 'test')
        nodes = [
            Node(os.path.join(here, 'faults_replay_node.py'), 'replay', ['_rate_hz:=%g' % args.rate_hz, '_name:=GO'],
                 work),
            Node('detector.py', 'detector', detector_args(work, actions), work),
            Node('robot_control.py', 'robot_control', [], work),
            Node('listener.py', 'listener', ['_data_dir:=' + work, '_project:=soak'], work),
        ]
        rospy.init_node('soak', anonymous=True)
        lock = threading.Lock()
        state = {'gestures': 0, 'ages': []}

        def on_gesture(msg):
            age = (rospy.Time.now() - msg.header.stamp).to_sec()
            with lock:
                state['gestures'] += 1
                state['ages'].append(age)
        rospy.Subscriber('gesture', Gesture, on_gesture, queue_size=1000)
        for node in nodes:
            node.start()
        if not wait_until(lambda: state['gestures'] > 0, 60.0, 0.1):
            raise SystemExit('no gesture within 60 s:\n' + '\n'.join(n.output()[-800:] for n in nodes))
        t0 = time.monotonic()
        samples = []
        while time.monotonic() - t0 < args.duration_s:
            time.sleep(args.sample_s)
            with lock:
                ages, state['ages'] = sorted(state['ages']), []
                count = state['gestures']
            sample = {'t_s': round(time.monotonic() - t0, 1), 'gestures': count,
                      'age_p95_s': round(ages[int(0.95 * (len(ages) - 1))], 4) if ages else None,
                      'rss_mb': {n.name: rss_mb(n.proc.pid) for n in nodes}}
            samples.append(sample)
            print(json.dumps(sample), flush=True)
            dead = [n.name for n in nodes if not n.alive()]
            if dead:
                raise SystemExit('nodes ended during the soak: %s' % dead)
        base = next((s for s in samples if s['t_s'] >= args.warmup_s), samples[0])
        last = samples[-1]
        growth = {n: round(last['rss_mb'][n] - base['rss_mb'][n], 2) for n in last['rss_mb']}
        worst_age = max(s['age_p95_s'] for s in samples if s['age_p95_s'] is not None)
        rate = (last['gestures'] - base['gestures']) / max(last['t_s'] - base['t_s'], 1e-9)
        verdict = {'duration_s': args.duration_s, 'rate_hz': args.rate_hz, 'rss_growth_mb': growth,
                   'worst_age_p95_s': worst_age, 'gesture_rate_hz': round(rate, 2),
                   'passed': (all(g < args.max_growth_mb for g in growth.values())
                              and worst_age < args.max_age_s and rate >= 0.95 * args.rate_hz)}
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        with open(args.out, 'w') as f:
            json.dump({'verdict': verdict, 'samples': samples}, f, indent=1)
        print(json.dumps(verdict))
        return 0 if verdict['passed'] else 1
    finally:
        for node in reversed(nodes):
            node.stop()
        core.terminate()
        core.wait(20)


if __name__ == '__main__':
    sys.exit(main())
