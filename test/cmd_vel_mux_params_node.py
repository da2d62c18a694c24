#!/usr/bin/env python3
"""rostest node: a bad cmd_vel_mux parameter or config file ends the node with exit code 2, naming it."""

import os
import signal
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rospy
import rostest

PACKAGE = rospkg.RosPack().get_path('sk_tracking')
SCRIPT = os.path.join(PACKAGE, 'scripts', 'cmd_vel_mux.py')
SHIPPED = os.path.join(PACKAGE, 'config', 'cmd_vel_mux.yaml')
RUN_TIMEOUT_S = 60  # generous for a busy machine; a refused parameter ends the node in about a second
SIGTERM_EXIT_S = 20

BAD = [('stop_repeats', '0'), ('stop_repeats', '.inf'), ('rate_hz', '.inf'), ('rate_hz', '1000'),
       ('rate_hz', 'fast'), ('output_topic', '"bad topic!"'), ('output_topic', 'fall/cmd_vel'),
       ('config', '/nonexistent/mux.yaml')]


class CmdVelMuxParams(unittest.TestCase):
    def run_node(self, name, *args):
        try:
            proc = subprocess.run([sys.executable, SCRIPT, '__name:=' + name] + list(args),
                                  capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
        except subprocess.TimeoutExpired as exc:
            self.fail('cmd_vel_mux kept running with a bad parameter:\n%s' % (exc.stderr or '')[-2000:])
        finally:
            if rospy.has_param('/' + name):  # rosrun's _name:= parameters outlive the node
                rospy.delete_param('/' + name)
        return proc

    def assert_refused(self, proc, name):
        self.assertEqual(proc.returncode, 2, proc.stderr[-2000:])
        self.assertIn('parameter %s' % name, proc.stderr)
        self.assertNotIn('Traceback', proc.stderr + proc.stdout)
        fatal = [line for line in proc.stderr.splitlines() if 'bad parameter' in line]
        self.assertEqual(len(fatal), 1, proc.stderr[-2000:])
        return fatal[0]

    def test_bad_parameters_exit_2_naming_them(self):
        for i, (name, value) in enumerate(BAD):
            with self.subTest(parameter=name, value=value):
                self.assert_refused(self.run_node('bad_cmd_vel_mux_%d' % i, '_%s:=%s' % (name, value)), name)

    def test_a_bad_config_file_exits_2_naming_file_line_and_key(self):
        with open(SHIPPED) as f:
            shipped = f.read()
        for i, (old, new, expected) in enumerate([
                ('timeout_s: 0.5 ', 'timeout_s: .inf ', 'inputs[0].timeout_s must be a finite number'),
                ('priority: 200', 'priority: 256', 'inputs[1].priority must be a whole number in [0, 255]'),
                ('kind: alarm', 'kind: siren', 'locks[0].kind must be one of'),
                ('topic: fall/cmd_vel', 'topic: gestures/cmd_vel', 'inputs[1].topic /gestures/cmd_vel is given twice'),
                ('    priority: 150\n', '    priority: 150\n    timout_s: 1.0\n', "locks[0]: unknown key 'timout_s'"),
                ('    priority: 100\n', '    priority: 100\n    priority: 90\n', "key 'priority' appears twice")]):
            self.assertIn(old, shipped)
            with self.subTest(case=expected), tempfile.NamedTemporaryFile('w', suffix='.yaml') as config:
                config.write(shipped.replace(old, new, 1))
                config.flush()
                line = self.assert_refused(self.run_node('file_cmd_vel_mux_%d' % i, '_config:=' + config.name),
                                           'config')
                self.assertIn('%s: line ' % config.name, line)
                self.assertIn(expected, line)

    def test_the_shipped_config_starts_and_sigterm_ends_the_node(self):
        proc = subprocess.Popen([sys.executable, SCRIPT, '__name:=shipped_cmd_vel_mux'], stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        try:
            lines = iter(proc.stdout.readline, '')
            started = next((line for line in lines if 'cmd_vel_mux: gestures' in line), None)
            self.assertTrue(started, 'cmd_vel_mux ended with the shipped config')
            self.assertIn('-> /cmd_vel', started)
            self.assertIsNone(proc.poll())
        finally:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=SIGTERM_EXIT_S)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                self.fail('cmd_vel_mux did not end on SIGTERM')


if __name__ == '__main__':
    rospy.init_node('cmd_vel_mux_params_test')
    rostest.rosrun('sk_tracking', 'cmd_vel_mux_params', CmdVelMuxParams, sys.argv)
