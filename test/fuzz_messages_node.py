#!/usr/bin/env python3
"""rostest node: every node that subscribes, sent random malformed messages on each of its input
topics, stays up, logs no traceback, and still takes in a good message and publishes afterwards
(issue #26).

Each node (fuzz_nodes.prepare's fixed arguments; the perception nodes fed by an image
topic) runs in a namespace of its own, three at a time. Its input topics and their types
are the master's: what the node subscribes once it is up. Per topic ``~messages_per_topic``
seeded messages go out, each once the node has taken the previous one in
(ros_helpers.messages_taken): half built field by field from random values (NaN,
infinities, extremes of every integer type, empty and huge strings and arrays, odd
stamps), half a good message with one or two fields replaced so. Then a good message
(:func:`good_messages`); the node must take it in, and a node of :data:`ANSWERING`
must publish something after it. ``~seed`` (default 26) or ``SK_FUZZ_SEED``; the failures name it.
"""

import concurrent.futures
import math
import os
import random
import shutil
import struct
import sys
import tempfile
import threading
import time
import unittest

import genpy
import rosgraph
import roslib.message
import rospy
import rostest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
import fuzz_nodes  # noqa: E402
from faults_replay_node import go_frame  # noqa: E402
from ros_helpers import messages_taken  # noqa: E402

WORKERS = 3
GRACE_S = 3.0
DEADLINE_S = 90.0
TAKE_TIMEOUT_S = 30.0  # a busy machine; a callback that hangs stays hung
#: Nodes that subscribe to nothing (jobs, sources with their own clock) or cannot run here.
SKIP = {'trainer.py': 'a job: no input topics', 'motion_detector.py': 'no motion bundle is made here'}
#: Topics that are not inputs the node acts on (ROS's own).
NOT_INPUTS = ('/clock', '/rosout', '/tf', '/tf_static')
#: Nodes that must publish after the good messages (the others may rightly stay silent on them:
#: a posture demo on a pose it does not know, a tracker with nobody to follow).
ANSWERING = ('holistic_publisher.py', 'operator_publisher.py', 'detector.py', 'robot_control.py',
             'cmd_vel_mux.py', 'rccar_movement.py', 'simulator.py', 'odom_path.py')
#: Publications that do not show a node answered (periodic, ROS's own).
NOT_ANSWERS = ('/rosout', '/diagnostics', '/clock')

INT_RANGES = {'int8': (-2 ** 7, 2 ** 7 - 1), 'uint8': (0, 2 ** 8 - 1), 'int16': (-2 ** 15, 2 ** 15 - 1),
              'uint16': (0, 2 ** 16 - 1), 'int32': (-2 ** 31, 2 ** 31 - 1), 'uint32': (0, 2 ** 32 - 1),
              'int64': (-2 ** 63, 2 ** 63 - 1), 'uint64': (0, 2 ** 64 - 1), 'char': (0, 255), 'byte': (-128, 127)}
FLOATS = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1.0, 0.5, -1.0, 1e308, -1e308, 5e-324, 1e-3, 640.0, 1e6]
FLOATS32 = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1.0, 0.5, -1.0, 3.4e38, -3.4e38, 1e-3, 640.0]
STRINGS = ['', 'GO', 'STOP', '1,0', '0,-1', '2,1', 'pose', 'right_hand', 'bgr8', 'mono8', 'a b', 'bad topic!',
           '/camera', 'x' * 5000,
           '\u00e9\u2603', '\x00', '1,1', '-1,-1', 'nan,nan', '0.0,0.0', 'GO' * 300]


def good_messages():
    """type -> a good message of it (one each node should act on)."""
    from geometry_msgs.msg import Twist
    from sensor_msgs.msg import Image
    from std_msgs.msg import String
    from sk_tracking.msg import Gesture
    image = Image(width=64, height=48, encoding='bgr8', step=64 * 3, data=bytes(64 * 48 * 3))
    image.header.frame_id = 'camera'
    gesture = Gesture(name='GO', action='GO', probability=0.9, source='fuzz')
    return {'sk_tracking/Holistic': lambda: go_frame(0, 'GO'), 'sensor_msgs/Image': lambda: image,
            'sk_tracking/Gesture': lambda: gesture, 'geometry_msgs/Twist': Twist,
            'std_msgs/String': lambda: String(data='0,1')}  # rccar_movement: drive


def random_value(slot_type, rng, depth=0):
    if slot_type.endswith(']'):
        base, count = slot_type[:-1].split('[')
        if base in ('uint8', 'char'):
            n = int(count) if count else rng.choice([0, 1, 3, 100, rng.randint(0, 50000)])
            return bytes(rng.getrandbits(8) for _ in range(min(n, 4096))) + bytes(max(0, n - 4096))
        n = int(count) if count else rng.choice([0, 1, 2, 3, 33, 132, 300, rng.randint(0, 700)])
        if depth > 1:
            n = min(n, 3)
        return [random_value(base, rng, depth + 1) for _ in range(n)]
    if slot_type in ('float64',):
        return rng.choice(FLOATS + [rng.uniform(-2, 2)])
    if slot_type == 'float32':
        return rng.choice(FLOATS32 + [rng.uniform(-2, 2)])
    if slot_type in INT_RANGES:
        low, high = INT_RANGES[slot_type]
        return rng.choice([low, high, 0, 1, rng.randint(low, high)])
    if slot_type == 'bool':
        return rng.random() < 0.5
    if slot_type == 'string':
        return rng.choice(STRINGS)
    if slot_type == 'time':
        return genpy.Time(rng.choice([0, 1, 2 ** 32 - 1, rng.randint(0, 2 ** 32 - 1)]), rng.randint(0, 999999999))
    if slot_type == 'duration':
        return genpy.Duration(rng.randint(-2 ** 31, 2 ** 31 - 1), rng.randint(0, 999999999))
    return random_message(roslib.message.get_message_class('std_msgs/Header' if slot_type == 'Header'
                                                           else slot_type), rng, depth + 1)


def random_message(cls, rng, depth=0):
    msg = cls()
    for slot, slot_type in zip(cls.__slots__, cls._slot_types):
        setattr(msg, slot, random_value(slot_type, rng, depth))
    return msg


def malformed(cls, good, rng):
    """A message built from random values, or ``good()`` with one or two fields replaced."""
    if good is None or rng.random() < 0.5:
        return random_message(cls, rng)
    msg = good()
    msg = type(msg)().deserialize(_serialize(msg))  # a copy to change
    for slot in rng.sample(list(cls.__slots__), min(2, len(cls.__slots__))):
        setattr(msg, slot, random_value(cls._slot_types[cls.__slots__.index(slot)], rng))
    return msg


def _serialize(msg):
    import io
    buff = io.BytesIO()
    msg.serialize(buff)
    return buff.getvalue()


class Outputs:
    """Counts every message a node publishes (AnyMsg), by topic."""

    def __init__(self, topics):
        self.lock = threading.Lock()
        self.count = 0
        self.subs = [rospy.Subscriber(t, rospy.AnyMsg, self._on, queue_size=100) for t in topics]

    def _on(self, _msg):
        with self.lock:
            self.count += 1

    def close(self):
        for sub in self.subs:
            sub.unregister()


def graph_of(node):
    """(subscribed topics -> type, published topics) of ``node`` from the master."""
    master = rosgraph.Master('/fuzz_messages')
    pubs, subs, _ = master.getSystemState()
    types = dict(master.getTopicTypes())
    inputs = {t: types.get(t) for t, nodes in subs if node in nodes and t not in NOT_INPUTS}
    outputs = [t for t, nodes in pubs if node in nodes and t not in NOT_ANSWERS]
    return inputs, outputs


def wait_taken(node, topic, before, run):
    deadline = time.monotonic() + TAKE_TIMEOUT_S
    while time.monotonic() < deadline:
        if not run.alive():
            return 'ended (exit %s)' % run.proc.returncode
        try:
            taken = messages_taken(node, topic)
            if taken > before:
                return None
            # Another publisher's connection closed: its messages left the sum.
            before = min(before, taken)
        except Exception as exc:  # the node's XML-RPC server went away or hangs
            return 'bus statistics failed: %s' % exc
        time.sleep(0.01)
    return 'took nothing on %s for %.0f s' % (topic, TAKE_TIMEOUT_S)


def fuzz_node(index, script, fixed, per_topic, seed, log_dir):
    rng = random.Random('%d:%s' % (seed, script))
    run = fuzz_nodes.Run(script, 'fm%d' % index, '/fm%d' % index, fixed, log_dir)
    problems, report = [], ''
    try:
        if run.wait_up_or_ended(GRACE_S, DEADLINE_S):
            return ['ended before any message (exit %s)' % run.code], run.output(), 'no inputs'
        inputs, outputs = graph_of(run.full_name)
        if script not in ANSWERING:
            outputs = []
        if not inputs:
            return [], '', 'no input topics'
        good = good_messages()
        pubs = {t: rospy.Publisher(t, roslib.message.get_message_class(kind), queue_size=10)
                for t, kind in inputs.items()}
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and not all(p.get_num_connections() for p in pubs.values()):
            time.sleep(0.05)
        sent = 0
        for topic, kind in sorted(inputs.items()):
            cls = roslib.message.get_message_class(kind)
            for _ in range(per_topic):
                msg = malformed(cls, good.get(kind), rng)
                try:
                    _serialize(msg)
                except (genpy.SerializationError, struct.error, TypeError, ValueError):
                    continue  # a value the wire format has no room for: rospy refuses to send it
                before = messages_taken(run.full_name, topic)
                pubs[topic].publish(msg)
                sent += 1
                problem = wait_taken(run.full_name, topic, before, run)
                if problem:
                    problems.append('after %d messages: %s' % (sent, problem))
                    break
            if problems:
                break
        if not problems:
            out = Outputs(outputs)
            for topic, kind in sorted(inputs.items()):
                make = good.get(kind, roslib.message.get_message_class(kind))
                before = messages_taken(run.full_name, topic)
                pubs[topic].publish(make())
                problem = wait_taken(run.full_name, topic, before, run)
                if problem:
                    problems.append('the good %s: %s' % (kind, problem))
            deadline = time.monotonic() + 10
            while outputs and not problems and out.count == 0 and time.monotonic() < deadline:
                time.sleep(0.05)
            if outputs and out.count == 0 and not problems:
                problems.append('published nothing on %s after the good messages' % outputs)
            out.close()
        for pub in pubs.values():
            pub.unregister()
        report = '%d messages on %s' % (sent, ', '.join('%s (%s)' % kv for kv in sorted(inputs.items())))
    finally:
        hang = run.stop()
        if hang:
            problems.append(hang)
        if run.tracebacks():
            problems.append('a traceback in its log')
    return problems, run.output(), report


class FuzzMessages(unittest.TestCase):

    def test_malformed_messages_never_end_a_node_and_it_answers_good_ones(self):
        seed = int(os.environ.get('SK_FUZZ_SEED', rospy.get_param('~seed', 26)))
        per_topic = int(rospy.get_param('~messages_per_topic', 40))
        log_dir = tempfile.mkdtemp(prefix='sk_fuzz_messages_')
        try:
            nodes = fuzz_nodes.prepare(log_dir)
            image_input = ['_source:=topic:camera/image_raw', '_solution:=pose', '_frame_timeout_s:=600']
            nodes['holistic_publisher.py'] = image_input
            nodes['operator_publisher.py'] = image_input
            nodes['detector.py'] = nodes['detector.py'] + ['_image_topic:=camera/image_raw']
            # The monitor's summary goes to a folder of this test, not the ROS home that rostests
            # running beside it share.
            nodes['demo_monitor.py'] = nodes['demo_monitor.py'] + ['_out_dir:=' + os.path.join(log_dir, 'demo_monitor')]
            # In the node's own namespace, not the global /cmd_command the two rc-car nodes share.
            for script in ('rccar_command.py', 'rccar_movement.py'):
                nodes[script] = nodes[script] + ['_command_topic:=cmd_command']
            scripts = [s for s in sorted(nodes) if s not in SKIP]
            with concurrent.futures.ThreadPoolExecutor(WORKERS) as pool:
                futures = [pool.submit(fuzz_node, i, s, nodes[s], per_topic, seed, log_dir)
                           for i, s in enumerate(scripts)]
                results = [f.result() for f in futures]
            failures = []
            for script, (problems, output, report) in zip(scripts, results):
                print('fuzz_messages: %s: %s%s' % (script, report, '; FAILED' if problems else ''))
                if problems:
                    failures.append('%s: %s\n%s' % (script, '; '.join(problems), output[-2000:]))
            print('fuzz_messages: seed %d, %d nodes, %d failed' % (seed, len(scripts), len(failures)))
            self.assertEqual(failures, [], 'seed %d:\n\n%s' % (seed, '\n\n'.join(failures)))
        finally:
            shutil.rmtree(log_dir, ignore_errors=True)


if __name__ == '__main__':
    rospy.init_node('fuzz_messages_test')
    rostest.rosrun('sk_tracking', 'fuzz_messages', FuzzMessages, sys.argv)
