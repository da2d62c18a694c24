#!/usr/bin/env python3
"""rostest node: every node that moves something stops (zero, or holds its targets) after
its last input, when its input process is killed, on SIGINT, with /clock stalled and with
/clock moved back; and SIGINT with a stalled /clock still ends it with its last zero.

Each mover (mover_inputs.movers()) runs twice as its own process (faults_replay_node.Node):
once in wall-clock time, once under use_sim_time with this node's /clock. The stop
latencies are printed and written to $ROS_HOME/mover_stops.json (the README's "What
happens when" figures). Deadlines are generous (a busy 2-core machine): the tests prove
the stops; make bench measures how fast they are.
"""

import json
import os
import signal
import sys
import threading
import time
import unittest

import rospkg
import rospy
import rostest
from rosgraph_msgs.msg import Clock

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from cmd_vel_probe import STOP_BOUND_S  # noqa: E402
from faults_replay_node import Node  # noqa: E402
from mover_inputs import SYNC_TIMEOUT_S, TIMEOUT_S, close, is_zero, movers  # noqa: E402
from ros_helpers import DEADLINE_S, wait_for, wait_for_connections  # noqa: E402

FEED_HZ = 20.0
HOLD_S = 0.5        # a target that did not change for this long is held
EXIT_BOUND_S = 10.0  # a node that hangs on SIGINT (it used to: > 20 s) never gets there
RESULTS = {}


class Output:
    """(wall time, values) of every message on the mover's output topic."""

    def __init__(self, topic, cls, values):
        self.lock = threading.Lock()
        self.samples = []
        self.values = values
        self.sub = rospy.Subscriber(topic, cls, self._on, queue_size=100)

    def _on(self, msg):
        with self.lock:
            self.samples.append((time.monotonic(), self.values(msg)))

    def since(self, t0):
        with self.lock:
            return [s for s in self.samples if s[0] >= t0]

    def last(self):
        with self.lock:
            return self.samples[-1] if self.samples else None


class Feed:
    """Publishes the mover's input from a thread, stamped with ``clock()``."""

    def __init__(self, topic, cls, make, clock):
        self.pub = rospy.Publisher(topic, cls, queue_size=10)
        self.make, self.clock = make, clock
        self.running = threading.Event()
        self.thread = None

    def start(self):
        self.running.set()
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def stop(self):
        self.running.clear()
        if self.thread is not None:
            self.thread.join()
        return time.monotonic()

    def _loop(self):
        while self.running.is_set() and not rospy.is_shutdown():
            self.pub.publish(self.make(self.clock()))
            time.sleep(1.0 / FEED_HZ)


class SimClock:
    """/clock at 100 Hz of wall time, one ROS second per wall second; can stall and jump back."""

    def __init__(self):
        self.pub = rospy.Publisher('/clock', Clock, queue_size=10, latch=True)
        self.now = rospy.Time.from_sec(1000.0)
        self.lock = threading.Lock()
        self.running = threading.Event()
        threading.Thread(target=self._loop, daemon=True).start()

    def __call__(self):
        with self.lock:
            return self.now

    def run(self, on=True):
        (self.running.set if on else self.running.clear)()

    def jump(self, seconds):
        with self.lock:
            self.now += rospy.Duration.from_sec(seconds)

    def _loop(self):
        while not rospy.is_shutdown():
            if self.running.is_set():
                with self.lock:
                    self.now += rospy.Duration.from_sec(0.01)
                    now = self.now
                self.pub.publish(Clock(clock=now))
            time.sleep(0.01)


class MoverStops(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.clock = SimClock()
        cls.log_dir = os.environ.get('ROS_LOG_DIR', '/tmp')

    @classmethod
    def tearDownClass(cls):
        path = os.path.join(rospkg.get_ros_home(), 'mover_stops.json')
        with open(path, 'w') as f:
            json.dump(RESULTS, f, indent=1, sort_keys=True)
        for name, figures in sorted(RESULTS.items()):
            print('mover_stops %-15s %s' % (name, ' '.join('%s=%.2f' % kv for kv in sorted(figures.items()))))

    # --- states -------------------------------------------------------------------------

    def moving(self, entry, out, t0):
        samples = out.since(t0)
        if entry['kind'] == 'velocity':
            return bool(samples) and not is_zero(samples[-1][1])
        if entry['kind'] == 'target':  # the targets change
            return len(samples) >= 2 and not close(samples[-1][1], samples[-2][1])
        return bool(samples) and not close(samples[-1][1], entry['rest'])  # the arm left its rest pose

    def wait_moving(self, entry, out, what):
        t0 = time.monotonic()
        wait_for(lambda: self.moving(entry, out, t0), what='%s moving (%s)' % (entry['script'], what),
                 timeout_s=DEADLINE_S)

    def stop_latency(self, entry, out, t0, bound_s, kind=None):
        """Seconds from ``t0`` to the stop: the first zero (velocity), the last change of the
        targets (target), the rest pose (arm). Fails past ``bound_s``."""
        deadline = t0 + bound_s
        kind = kind or entry['kind']

        def stopped():
            samples = out.since(t0)
            if kind == 'velocity':
                hit = next((t for t, v in samples if is_zero(v)), None)
                return hit - t0 if hit is not None else None
            if kind == 'arm':
                hit = next((t for t, v in samples if close(v, entry['rest'])), None)
                return hit - t0 if hit is not None else None
            # Targets hold: none changed for HOLD_S (a silent node changes none either).
            changes = [t for (t, v), (_, w) in zip(samples[1:], samples) if not close(v, w)]
            quiet_since = max(changes[-1] if changes else t0, t0)
            if time.monotonic() - quiet_since >= HOLD_S:
                return quiet_since - t0
            return None

        while time.monotonic() < deadline:
            latency = stopped()
            if latency is not None:
                return latency
            time.sleep(0.02)
        self.fail('%s did not stop within %.1f s of its cause; last output %s'
                  % (entry['script'], bound_s, out.last()))

    # --- one mover ----------------------------------------------------------------------

    def start(self, name, entry, sim_time):
        rospy.set_param('/use_sim_time', sim_time)
        node = Node(entry['script'], name + ('_sim' if sim_time else ''), entry['args'], self.log_dir).start()
        return node

    def check(self, name):
        only = os.environ.get('SK_TRACKING_MOVERS')  # a comma list, to run some movers by hand
        if only and name not in only.split(','):
            self.skipTest('SK_TRACKING_MOVERS=%s' % only)
        self.feeds, self.feeders = [], []
        try:
            self._check(name)
        finally:  # nothing of this mover may feed the next one
            for feed in self.feeds:
                feed.stop()
            for feeder in self.feeders:
                feeder.kill(signal.SIGKILL)

    def feed(self, topic, cls, make, clock):
        feed = Feed(topic, cls, make, clock)
        self.feeds.append(feed)
        return feed

    def _check(self, name):
        entry = movers()[name]
        figures = RESULTS.setdefault(name, {})
        out = Output(*entry['output'])
        topic, cls, make = entry['input']
        margin_s = TIMEOUT_S + STOP_BOUND_S

        # Wall-clock time: the last input, the input process killed, SIGINT.
        node = self.start(name, entry, False)
        try:
            feed = self.feed(topic, cls, make, rospy.Time.now)
            wait_for_connections(feed.pub)
            feed.start()
            self.wait_moving(entry, out, 'fed')
            figures['last_input_s'] = self.stop_latency(entry, out, feed.stop(), margin_s + 1.0)
            feeder = Node(os.path.join(HERE, 'mover_feed_node.py'), 'feed_' + name, ['_mover:=' + name],
                          self.log_dir).start()
            self.feeders.append(feeder)
            self.wait_moving(entry, out, 'fed by its own process')
            feeder.kill(signal.SIGKILL)
            figures['input_killed_s'] = self.stop_latency(entry, out, time.monotonic(), margin_s + 1.0)
            feed.start()
            self.wait_moving(entry, out, 'fed again')
            t0 = time.monotonic()
            node.proc.send_signal(signal.SIGINT)
            node.proc.wait(EXIT_BOUND_S)
            feed.stop()
            figures['sigint_s'] = self.stop_latency(entry, out, t0, EXIT_BOUND_S)
            figures['sigint_exit_s'] = time.monotonic() - t0
        finally:
            node.stop()

        # Sim time: /clock stalled, /clock moved back, SIGINT with /clock stalled.
        clock = self.clock
        clock.run(True)
        node = self.start(name, entry, True)
        try:
            feed = self.feed(topic, cls, make, clock)
            wait_for_connections(feed.pub)
            feed.start()
            self.wait_moving(entry, out, 'fed in sim time')
            clock.run(False)
            # An arm counts its hold in ROS time: with /clock stalled it holds its pose
            # (no new target), which is its stop.
            figures['clock_stalled_s'] = self.stop_latency(entry, out, feed.stop(), SYNC_TIMEOUT_S + STOP_BOUND_S,
                                                           kind='target' if entry['kind'] == 'arm' else None)
            clock.run(True)
            feed.start()
            self.wait_moving(entry, out, 'fed after the stall')
            feed.stop()
            clock.jump(-30.0)
            figures['clock_back_s'] = self.stop_latency(entry, out, time.monotonic(), margin_s + 1.0)
            feed.start()
            self.wait_moving(entry, out, 'fed after /clock went back (its loop survived)')
            clock.run(False)
            t0 = time.monotonic()
            node.proc.send_signal(signal.SIGINT)
            node.proc.wait(EXIT_BOUND_S)
            feed.stop()
            figures['sigint_stalled_exit_s'] = time.monotonic() - t0
            if entry['kind'] == 'velocity':
                self.stop_latency(entry, out, t0, EXIT_BOUND_S)
        finally:
            node.stop()
            clock.run(True)
            rospy.set_param('/use_sim_time', False)
            out.sub.unregister()

    def test_robot_control(self):
        self.check('robot_control')

    def test_robot_control_takes_a_future_stamp_as_now(self):
        """One GO stamped an hour ahead (video time): zero after the watchdog's timeout,
        not after an hour, nor after the wall-clock backstop (30 s here)."""
        only = os.environ.get('SK_TRACKING_MOVERS')
        if only and 'robot_control' not in only.split(','):
            self.skipTest('SK_TRACKING_MOVERS=%s' % only)
        entry = movers()['robot_control']
        out = Output(*entry['output'])
        self.clock.run(True)
        rospy.set_param('/use_sim_time', True)
        node = Node(entry['script'], 'robot_control_future', entry['args'] + ['_sync_timeout_s:=30'],
                    self.log_dir).start()
        try:
            topic, cls, make = entry['input']
            pub = rospy.Publisher(topic, cls, queue_size=10)
            wait_for_connections(pub)
            wait_for_connections(self.clock.pub)  # /clock is latched: it has the time on connecting
            wait_for_connections(out.sub)  # one GO makes few Twists: none may go before we listen
            t0 = time.monotonic()
            pub.publish(make(self.clock() + rospy.Duration.from_sec(3600.0)))
            # It drove (a Twist that is not zero; it may already have stopped when looked at) ...
            wait_for(lambda: any(not is_zero(v) for _, v in out.since(t0)),
                     what='robot control driving on the GO')
            # ... and stopped after its timeout, not after an hour nor after the 30 s backstop.
            latency = self.stop_latency(entry, out, t0, TIMEOUT_S + STOP_BOUND_S)
            RESULTS.setdefault('robot_control', {})['future_stamp_s'] = latency
        finally:
            node.stop()
            rospy.set_param('/use_sim_time', False)
            out.sub.unregister()

    def test_fall_detector_sway(self):
        self.check('fall_detector')

    def test_rccar_movement(self):
        self.check('rccar_movement')

    def test_user_tracking_gimbal(self):
        self.check('user_tracking')

    def test_drone_control(self):
        self.check('drone_control')

    def test_hand_follower_pan_tilt(self):
        self.check('hand_follower')

    def test_cmd_vel_mux(self):
        self.check('cmd_vel_mux')

    def test_arm_poses(self):
        self.check('arm_poses')


if __name__ == '__main__':
    rospy.init_node('mover_stops_test')
    rostest.rosrun('sk_tracking', 'mover_stops', MoverStops)
