#!/usr/bin/env python3
"""rostest node: robot control, the simulator and the detector report on /diagnostics.

Robot control and the simulator it drives: "moving" with the gesture and command rates
while gestures arrive; robot control "stopped (no gesture for 0.50 s)" at WARN (its source
is silent) and the simulator "stopped" once they end. Detector: OK with the input rate and
the gesture while landmarks arrive, WARN "no landmarks for ..." when they stop.
"""

import os
import shutil
import sys
import tempfile
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
from cmd_vel_probe import GestureSender  # noqa: E402
from pose_stream import Streamer, pose_frame, start_detector  # noqa: E402
from ros_helpers import DEADLINE_S, Collector, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.ros.diagnostics import NAME_PATTERN  # noqa: E402

OK, WARN = DiagnosticStatus.OK, DiagnosticStatus.WARN


class Statuses:
    """The newest status of each name on /diagnostics."""

    def __init__(self):
        self.collector = Collector('/diagnostics', DiagnosticArray)

    def newest(self, name):
        for array in reversed(self.collector.messages()):
            for status in array.status:
                if status.name == name:
                    return status
        return None

    def wait_for(self, name, until, what):
        self.collector.take()  # only statuses published from now on
        return wait_for(lambda: self.newest(name), lambda s: s is not None and until(s, values(s)), DEADLINE_S,
                        '%s: %s' % (name, what))


def values(status):
    return {kv.key: kv.value for kv in status.values}


class Diagnostics(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('diagnostics_test')
        cls.statuses = Statuses()

    def test_robot_control_and_simulator_report_moving_then_stopped(self):
        sender = GestureSender(rate_hz=20.0)
        wait_for_connections(sender.pub)
        sender.start('GO', 'GO')
        try:
            rc = self.statuses.wait_for('robot_control: velocity output',
                                        lambda s, v: s.level == OK and s.message == 'moving'
                                        and float(v['gesture_rate_hz']) > 5 and float(v['twist_rate_hz']) > 5,
                                        'OK, moving, gestures and Twists flowing')
            self.assertEqual(values(rc)['linear_mps'], '0.3')
            self.assertLess(float(values(rc)['last_gesture_age_s']), 1.0)
            sim = self.statuses.wait_for('simulator: simulated robots',
                                         lambda s, v: s.message == 'moving' and float(v['command_rate_hz']) > 5,
                                         'moving on robot control\'s commands')
            self.assertEqual(sim.level, OK)
            self.assertGreater(float(values(sim)['state_rate_hz']), 5)
        finally:
            sender.stop()
        rc = self.statuses.wait_for('robot_control: velocity output',
                                    lambda s, v: v['state'] == 'stopped', 'stopped after the gestures end')
        self.assertEqual(rc.level, WARN)
        self.assertTrue(rc.message.startswith('stopped (no gesture for 0.50 s); no gesture for'), rc.message)
        self.assertEqual(values(rc)['stop_reason'], 'no gesture for 0.50 s')
        self.statuses.wait_for('simulator: simulated robots', lambda s, v: s.message == 'stopped' and v['linear_mps'] == '0',
                               'stopped once the commands end')

    def test_every_status_is_named_one_way_with_a_real_hardware_id(self):
        # Issue #24: "<node>: <what>" everywhere, and what the status is about.
        self.statuses.collector.take()
        expected = {'robot_control: velocity output': '/cmd_vel', 'simulator: simulated robots': 'pybullet husky base'}
        seen = wait_for(lambda: {s.name: s for a in self.statuses.collector.messages() for s in a.status},
                        lambda got: set(expected) <= set(got), DEADLINE_S, 'both nodes\' statuses')
        for name, status in seen.items():
            self.assertRegex(name, NAME_PATTERN)
            self.assertNotIn(status.hardware_id.strip().lower(), ('', 'none'), name)
        self.assertEqual({n: seen[n].hardware_id for n in expected}, expected)

    def test_detector_reports_its_input_and_when_it_stops(self):
        data_dir = tempfile.mkdtemp(prefix='sk_tracking_diagnostics_')
        log = open(os.path.join(data_dir, 'detector.log'), 'w')
        detector = start_detector(data_dir, log, '_input_timeout_s:=1.0', '_smoothing_frames:=2')
        try:
            streamer = Streamer('H_Topic', pose_frame('GO'))
            try:
                status = self.statuses.wait_for('detector: gesture detection',
                                                lambda s, v: s.level == OK and v['gesture'] == 'GO'
                                                and float(v['input_rate_hz']) > 5,
                                                'OK, recognising GO, landmarks flowing')
                self.assertTrue(status.message.startswith('recognising GO ('), status.message)
                self.assertEqual((values(status)['smoothing_frames'], values(status)['threshold']), ('2', '0.7'))
                self.assertEqual(values(status)['dropped_messages'], '0')
            finally:
                streamer.stop()
            status = self.statuses.wait_for('detector: gesture detection', lambda s, v: s.level == WARN,
                                            'WARN once the landmarks stop')
            self.assertEqual(status.hardware_id, '/H_Topic')
            self.assertTrue(status.message.startswith('no landmarks for '), status.message)
        finally:
            detector.terminate()
            detector.wait(timeout=DEADLINE_S)
            log.close()
            shutil.rmtree(data_dir, ignore_errors=True)


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'diagnostics', Diagnostics)
