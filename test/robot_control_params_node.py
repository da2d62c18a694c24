#!/usr/bin/env python3
"""rostest node: a bad robot control parameter ends the node with exit code 2, naming it.

Among them the issue #17 cases: a robot YAML (loaded as roslaunch's ``<rosparam
command="load">`` does) with ``timeout_s: .inf``, or with a second ``timeout_s: 30`` later
in the file (the loader keeps the last), and every other safety number beyond its bound;
an illegal topic name, which used to log FATAL and leave the node running. The launch
files pass the YAML's path instead (``robot_config``), which robot control reads strictly:
a duplicate key within bounds, an unknown key or an anchor is refused naming file and line.
"""

import os
import signal
import subprocess
import sys
import tempfile
import unittest

import rosparam
import rospkg
import rospy
import rostest

SCRIPT = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts', 'robot_control.py')
SUMMIT = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'config', 'robots', 'summit_xl.yaml')
SUMMIT_SLOW = os.path.join(os.path.dirname(SUMMIT), 'summit_xl_slow.yaml')
RUN_TIMEOUT_S = 60  # generous for a busy machine; a refused parameter ends the node in about a second
SIGTERM_ROUNDS = 6
SIGTERM_EXIT_S = 20  # it exits in about a second; a hung node never does

BAD = [('timeout_s', '-1'), ('cmd_vel_topics', '[]'), ('linear_speed_mps', '2.0'),
       ('rate_hz', 'fast'), ('max_linear_accel_mps2', '0'),
       # issue #17: values that switched a limit off or crashed the node with a traceback
       ('timeout_s', '.inf'), ('timeout_s', '30'), ('rate_hz', '.inf'), ('rate_hz', '1000'),
       ('max_linear_accel_mps2', '.inf'), ('max_angular_accel_radps2', '.inf'), ('stop_repeats', '.inf'),
       ('stop_repeats', '.nan'), ('max_linear_mps', '.inf'), ('cmd_vel_topics', '["bad topic!"]')]


class RobotControlParams(unittest.TestCase):
    def run_node(self, name, *args):
        try:
            proc = subprocess.run([sys.executable, SCRIPT, '__name:=' + name] + list(args),
                                  capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
        except subprocess.TimeoutExpired as exc:
            self.fail('robot control kept running with a bad parameter:\n%s' % (exc.stderr or '')[-2000:])
        finally:
            if rospy.has_param('/' + name):
                rospy.delete_param('/' + name)
        return proc

    def assert_refused(self, proc, name):
        self.assertEqual(proc.returncode, 2, proc.stderr[-2000:])
        self.assertIn('parameter %s' % name, proc.stderr)
        self.assertNotIn('Traceback', proc.stderr + proc.stdout)

    def test_bad_parameters_exit_2_naming_them(self):
        for i, (name, value) in enumerate(BAD):
            with self.subTest(parameter=name, value=value):
                self.assert_refused(self.run_node('bad_robot_control_%d' % i, '_%s:=%s' % (name, value)), name)

    def test_robot_yaml_that_switches_the_watchdog_off_is_refused(self):
        with open(SUMMIT) as f:
            summit = f.read()
        for i, (text, name) in enumerate([
                (summit.replace('timeout_s: 0.5', 'timeout_s: .inf'), 'timeout_s'),
                (summit + 'timeout_s: 30\n', 'timeout_s'),  # a duplicate later in the file wins in rosparam
                (summit.replace('rate_hz: 20.0', 'rate_hz: .inf'), 'rate_hz'),
                (summit.replace('stop_repeats: 3', 'stop_repeats: .inf'), 'stop_repeats')]):
            with self.subTest(case=i), tempfile.NamedTemporaryFile('w', suffix='.yaml') as robot:
                robot.write(text)
                robot.flush()
                node = 'yaml_robot_control_%d' % i
                for params, namespace in rosparam.load_file(robot.name, default_namespace='/' + node):
                    rosparam.upload_params(namespace, params)
                self.assert_refused(self.run_node(node), name)

    def test_robot_config_file_with_a_duplicate_key_exits_2_naming_file_and_line(self):
        """The launch files pass the YAML's path (robot_config); robot control reads it strictly.

        A second ``timeout_s: 1.5`` is within the bound, so only the strict reading stops it
        (roslaunch's <rosparam file> would have let it win over the 0.5 above it).
        """
        with open(SUMMIT) as f:
            summit = f.read()
        lines = summit.splitlines()
        added_line = len(lines) + 1
        first_line = 1 + next(i for i, line in enumerate(lines) if line.startswith('timeout_s:'))
        rate_line = 1 + next(i for i, line in enumerate(lines) if line.startswith('rate_hz:'))
        for i, (text, expected) in enumerate([
                (summit + 'timeout_s: 1.5\n', "line %d: key 'timeout_s' appears twice in one mapping (first on line %d)"
                 % (added_line, first_line)),
                (summit + 'timout_s: 1.5\n', "line %d: unknown key 'timout_s'" % added_line),
                (summit.replace('rate_hz: 20.0', 'rate_hz: &r 20.0'), 'line %d: anchor &r' % rate_line)]):
            with self.subTest(case=i), tempfile.NamedTemporaryFile('w', suffix='.yaml') as robot:
                robot.write(text)
                robot.flush()
                proc = self.run_node('file_robot_control_%d' % i, '_robot_config:=' + robot.name)
                self.assert_refused(proc, 'robot_config')
                self.assertIn('%s: %s' % (robot.name, expected), proc.stderr)
        proc = self.run_node('missing_robot_control', '_robot_config:=/nonexistent/robot.yaml')
        self.assert_refused(proc, 'robot_config')
        self.assertIn('/nonexistent/robot.yaml', proc.stderr)

    def test_robot_config_values_apply_and_explicit_parameters_override_them(self):
        # summit_xl_slow.yaml: 0.05 m/s, timeout 0.5 s; an explicit _timeout_s wins over the file.
        for node, extra, expected in [('slow_robot_control_explicit', ['_timeout_s:=1.25'], 'timeout 1.25 s, 0.05 m/s'),
                                      ('slow_robot_control_file', [], 'timeout 0.50 s, 0.05 m/s')]:
            try:
                line = self.start_and_sigterm(node, '_robot_config:=' + SUMMIT_SLOW, *extra)
            finally:
                if rospy.has_param('/' + node):  # rosrun's _name:= parameters outlive the node
                    rospy.delete_param('/' + node)
            self.assertIn(expected, line)

    def test_shipped_summit_yaml_is_accepted_and_sigterm_ends_the_node(self):
        """The control case: the same loading path with the shipped file starts the node.

        SIGTERM (kill, systemd, docker stop) right after the start-up line used to hang the
        node for good: rospy's signal handler deadlocked with the master call of that log
        line on the main thread. The race is timing-dependent, hence several rounds.
        """
        node = 'summit_robot_control'
        for params, namespace in rosparam.load_file(SUMMIT, default_namespace='/' + node):
            rosparam.upload_params(namespace, params)
        try:
            for round_ in range(SIGTERM_ROUNDS):
                with self.subTest(round=round_):
                    self.start_and_sigterm(node)
        finally:
            rospy.delete_param('/' + node)

    def start_and_sigterm(self, node, *args):
        """Starts robot control, waits for its start-up line, SIGTERMs it; returns the line."""
        proc = subprocess.Popen([sys.executable, SCRIPT, '__name:=' + node] + list(args), stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        try:
            # The start-up line comes after every parameter was checked (EOF: it ended).
            lines = iter(proc.stdout.readline, '')
            started = next((line for line in lines if 'robot control: gesture ->' in line), None)
            self.assertTrue(started, 'robot control ended with the shipped config')
            self.assertIsNone(proc.poll())
        finally:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=SIGTERM_EXIT_S)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
                self.fail('robot control did not end on SIGTERM:\n%s' % proc.stdout.read()[-2000:])
        return started


if __name__ == '__main__':
    rospy.init_node('robot_control_params_test')
    rostest.rosrun('sk_tracking', 'robot_control_params', RobotControlParams, sys.argv)
