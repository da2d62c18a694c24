#!/usr/bin/env python3
"""rostest node for cmd_vel_mux.test: priority, dead inputs, locks, every input silent.

The mux runs with test/cmd_vel_mux_test.yaml: inputs ``low`` (priority 10) and ``high``
(20), both with a 0.5 s timeout; a Bool lock ``stop`` (15) between them and the fall
alarm (255) above both; output on ``base/cmd_vel``, 3 zeros on a stop.
"""

import math
import os
import signal
import sys
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import Twist
from std_msgs.msg import Bool, String

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from cmd_vel_probe import STOP_BOUND_S, TwistProbe, is_zero  # noqa: E402
from faults_replay_node import Node  # noqa: E402
from ros_helpers import DEADLINE_S, Collector, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.msg import Alarm  # noqa: E402

OUT = 'base/cmd_vel'
TIMEOUT_S = 0.5
STOP_REPEATS = 3
HELD_MESSAGES = 20  # messages that must all keep their speed while a lock below the input is held
HOLD_CHECK_S = 1.0  # how long a held lock is watched (the low input sends 20 Twists meanwhile)
STOP_REPEATS = 3    # the mux's stop_repeats (cmd_vel_mux.test)
QUIET_S = 1.5


class Sender:
    """Publishes one Twist (linear.x) on a topic at a fixed rate from a thread until stopped."""

    def __init__(self, topic, rate_hz=20.0):
        self.pub = rospy.Publisher(topic, Twist, queue_size=10)
        self.period_s = 1.0 / rate_hz
        self.thread = None
        self.running = threading.Event()
        self.last_sent_s = None

    def start(self, linear_x):
        self.stop()
        self.running.set()
        self.thread = threading.Thread(target=self._loop, args=(linear_x,), daemon=True)
        self.thread.start()

    def stop(self):
        """Stops sending; returns the wall time of the last Twist sent."""
        if self.thread is not None:
            self.running.clear()
            self.thread.join()
            self.thread = None
        return self.last_sent_s

    def _loop(self, linear_x):
        twist = Twist()
        twist.linear.x = linear_x
        while self.running.is_set() and not rospy.is_shutdown():
            self.pub.publish(twist)
            self.last_sent_s = time.monotonic()
            time.sleep(self.period_s)


def speed(x):
    return lambda twist: twist.linear.x == x and not is_zero(twist) if x else is_zero(twist)


class CmdVelMuxTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('cmd_vel_mux_test')
        cls.probe = TwistProbe((OUT,))
        cls.low, cls.high = Sender('low/cmd_vel'), Sender('high/cmd_vel')
        cls.stop_lock = rospy.Publisher('stop', Bool, queue_size=1, latch=True)
        cls.alarm = rospy.Publisher('alarm', Alarm, queue_size=1, latch=True)
        cls.selected = Collector('cmd_vel_mux/selected', String)
        cls.diagnostics = Collector('/diagnostics', DiagnosticArray)
        for endpoint in (cls.low.pub, cls.high.pub, cls.stop_lock, cls.alarm, cls.probe.subscribers[0]):
            wait_for_connections(endpoint)

    def tearDown(self):
        self.low.stop()
        self.high.stop()
        self.stop_lock.publish(Bool(False))
        self.alarm.publish(Alarm(active=False))
        self.probe.wait_quiet(OUT, QUIET_S)

    # --- helpers -----------------------------------------------------------------------------

    def expect(self, x, after_s, what):
        """Waits for a Twist with linear.x == x (zero for 0) after ``after_s``; returns its time."""
        hit = self.probe.wait_for(speed(x), OUT, DEADLINE_S, after_s=after_s)
        self.assertIsNotNone(hit, 'no Twist with linear.x %g on %s: %s; last %s'
                             % (x, OUT, what, self.probe.last(OUT)))
        return hit[0]

    def messages_after(self, after_s, n, what):
        """The first ``n`` Twists received after ``after_s`` (waits for them)."""
        got = wait_for(lambda: [m for t, m in self.probe.messages(OUT) if t > after_s], lambda ms: len(ms) >= n,
                       what='%d Twists on %s %s' % (n, OUT, what))
        return got[:n]

    def switch_time(self, old_x, new_x, what):
        """When the first Twist with ``new_x`` came after the last one with ``old_x`` (waits for it)."""
        def switch():
            messages = self.probe.messages(OUT)
            last_old = max((t for t, m in messages if m.linear.x == old_x), default=0.0)
            return next((t for t, m in messages if t > last_old and m.linear.x == new_x), None)
        return wait_for(switch, lambda t: t is not None, what='%s (linear.x %g after the last %g on %s)'
                        % (what, new_x, old_x, OUT))

    def wait_selected(self, name):
        wait_for(lambda: [m.data for m in self.selected.messages()][-1:], lambda got: got == [name],
                 what='~selected to say %r' % name)

    def held_at_zero(self, after_s, what):
        """While a lock holds the base: a bounded wait (stillness cannot be polled for), then
        every Twist since ``after_s`` is zero: at most the stop's repeats, then silence."""
        time.sleep(HOLD_CHECK_S)
        messages = [m for t, m in self.probe.messages(OUT) if t >= after_s]
        self.assertTrue(messages, 'no zero on %s %s' % (OUT, what))
        self.assertLessEqual(len(messages), STOP_REPEATS, 'the stop repeats, then silence: %s' % what)
        self.assert_speeds(messages, 0.0, what)

    def assert_speeds(self, messages, x, what):
        self.assertEqual([m.linear.x for m in messages], [x] * len(messages), what)

    # --- tests -------------------------------------------------------------------------------

    def test_1_the_higher_priority_input_overrides_the_lower_one(self):
        self.high.start(0.3)
        first_s = self.expect(0.3, time.monotonic(), 'the high input alone drives')
        self.low.start(0.1)  # a newcomer, but of lower priority: it must not take over
        self.assert_speeds(self.messages_after(first_s, HELD_MESSAGES, 'while both run'), 0.3,
                           'only the high input goes out while both run')
        self.wait_selected('high')
        self.high.stop()
        self.expect(0.1, time.monotonic(), 'the low input alone drives')
        self.wait_selected('low')
        high_s = time.monotonic()
        self.high.start(0.3)
        first_s = self.expect(0.3, high_s, 'the high input takes over')
        self.assert_speeds(self.messages_after(first_s, HELD_MESSAGES, 'while both run'), 0.3,
                           'only the high input goes out while both run')
        self.wait_selected('high')

    def test_2_a_stopped_publisher_is_ignored_after_its_timeout(self):
        self.low.start(0.1)
        self.high.start(0.3)
        first_s = self.expect(0.3, time.monotonic(), 'high drives')
        self.messages_after(first_s, 5, 'while high drives')
        last_s = self.high.stop()
        low_s = self.switch_time(0.3, 0.1, 'the low input drives once high is stale')
        rospy.loginfo('cmd_vel_mux: low drives %.3f s after the high input stopped (timeout %.2f s)',
                      low_s - last_s, TIMEOUT_S)
        self.assertGreater(low_s - last_s, TIMEOUT_S * 0.9, 'switched before the high input timed out')
        self.assertLess(low_s - last_s, TIMEOUT_S + STOP_BOUND_S)
        self.wait_selected('low')

    def test_3_a_killed_publisher_process_is_ignored_after_its_timeout(self):
        self.low.start(0.1)
        source = Node(os.path.join(HERE, 'twist_source_node.py'), 'killed_twist_source',
                      ['_linear_x:=0.7', '_rate_hz:=20', 'cmd_vel:=high/cmd_vel'], log_dir=tempfile.gettempdir())
        source.start()
        try:
            self.expect(0.7, time.monotonic(), 'the twist source process drives (high)')
            killed_s = time.monotonic()
            self.assertEqual(source.kill(signal.SIGKILL), -signal.SIGKILL)
            low_s = self.switch_time(0.7, 0.1, 'the low input drives once the killed source is stale')
            rospy.loginfo('cmd_vel_mux: low drives %.3f s after SIGKILL of the high source', low_s - killed_s)
            self.assertLess(low_s - killed_s, TIMEOUT_S + STOP_BOUND_S)
            self.assertFalse([m for t, m in self.probe.messages(OUT) if t > low_s and m.linear.x == 0.7])
        finally:
            source.kill()
        stopped_s = self.low.stop()
        zero_s = self.expect(0, stopped_s, 'every input dead: zero')
        rospy.loginfo('cmd_vel_mux: zero %.3f s after the last input stopped', zero_s - stopped_s)

    def test_4_a_held_lock_forces_zero_and_releasing_it_drives_again(self):
        self.low.start(0.1)
        self.expect(0.1, time.monotonic(), 'low drives')
        locked_s = time.monotonic()
        self.stop_lock.publish(Bool(True))
        zero_s = self.expect(0, locked_s, 'the stop lock is held')
        rospy.loginfo('cmd_vel_mux: zero %.3f s after the lock was taken', zero_s - locked_s)
        self.held_at_zero(zero_s, 'the lock holds zero while the low input keeps sending')
        self.wait_selected('')
        released_s = time.monotonic()
        self.stop_lock.publish(Bool(False))
        self.expect(0.1, released_s, 'the lock released')
        # The fall alarm (255) is above both inputs; the stop lock (15) is below high.
        self.high.start(0.3)
        self.expect(0.3, time.monotonic(), 'high drives')
        self.stop_lock.publish(Bool(True))
        self.assert_speeds(self.messages_after(time.monotonic(), HELD_MESSAGES, 'stop lock held below high'), 0.3,
                           'an input above the lock still drives')
        alarm_s = time.monotonic()
        self.alarm.publish(Alarm(active=True))
        zero_s = self.expect(0, alarm_s, 'the fall alarm is active')
        self.held_at_zero(zero_s, 'the alarm holds zero')
        self.alarm.publish(Alarm(active=False))
        self.expect(0.3, time.monotonic(), 'the alarm is inactive again')

    def test_5_every_input_silent_gives_zero_stop_repeats_times_then_silence(self):
        self.low.start(0.1)
        self.high.start(0.3)
        self.expect(0.3, time.monotonic(), 'high drives')
        self.high.stop()
        last_s = self.low.stop()
        zero_s = self.expect(0, last_s, 'every input silent')
        rospy.loginfo('cmd_vel_mux: first zero %.3f s after the last input (timeout %.2f s)', zero_s - last_s, TIMEOUT_S)
        self.probe.wait_quiet(OUT, QUIET_S)
        after = [m for t, m in self.probe.messages(OUT) if t >= zero_s]
        self.assertEqual(len(after), STOP_REPEATS, 'stop_repeats zeros, then silence')
        self.assertTrue(all(is_zero(m) for m in after))
        self.wait_selected('')

    def test_6_non_finite_twists_are_dropped_and_are_no_sign_of_life(self):
        self.low.start(0.1)
        self.expect(0.1, time.monotonic(), 'low drives')
        nan_s = time.monotonic()
        self.low.start(float('nan'))
        self.expect(0, nan_s, 'only NaN Twists: the input is stale')
        self.assertFalse([m for _, m in self.probe.messages(OUT) if not math.isfinite(m.linear.x)])

    def test_7_diagnostics_name_the_selected_input(self):
        self.low.start(0.1)
        self.expect(0.1, time.monotonic(), 'low drives')

        def statuses():
            return [s for array in self.diagnostics.messages() for s in array.status
                    if s.name == 'cmd_vel_mux: velocity mux']
        wait_for(statuses, lambda got: any(s.message == 'driving from low' for s in got),
                 what='a "cmd_vel_mux: velocity mux" status "driving from low" on /diagnostics')


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'cmd_vel_mux_system', CmdVelMuxTest, sys.argv)
