#!/usr/bin/env python3
"""rostest node: a bad topic name, frame id or node name ends the node with exit 2 and one line.

Issue #26's trial: each of these logged a FATAL line (the master refusing the name) and
the node kept running, deaf or mute, or was taken and was wrong (``frame_id:=/camera``,
``cmd_vel_topics: [/clock]``). Each case runs the node, or its launch file, and wants
exit code 2, exactly one line saying "bad parameter" or "bad name" that names the
parameter or argument, and no traceback.
"""

import concurrent.futures
import os
import re
import signal
import subprocess
import sys
import time
import unittest

import rospkg
import rospy
import rostest

SCRIPTS = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts')
RUN_TIMEOUT_S = 90  # generous for a busy machine; a refused name ends a node in a second or two
WORKERS = 3
BAD = 'bad topic!'

#: (script, arguments, what the one line must name).
CASES = [
    ('rccar_movement.py', ['_command_topic:=' + BAD], 'parameter command_topic'),
    ('rccar_command.py', ['_command_topic:=' + BAD], 'parameter command_topic'),
    ('holistic_publisher.py', ['_topic:=' + BAD], 'parameter topic'),
    ('holistic_publisher.py', ['_image_topic:=' + BAD], 'parameter image_topic'),
    ('holistic_publisher.py', ['_marker_topic:=' + BAD], 'parameter marker_topic'),
    ('holistic_publisher.py', ['_frame_id:=/camera'], 'parameter frame_id'),
    ('holistic_publisher.py', ['_frame_id:=a b'], 'parameter frame_id'),
    ('holistic_publisher.py', ['_video_time:=true', '_sync_topics:=[ok, "%s"]' % BAD], 'parameter sync_topics'),
    ('operator_publisher.py', ['_people_topic:=' + BAD], 'parameter people_topic'),
    ('operator_publisher.py', ['_operator_topic:=' + BAD], 'parameter operator_topic'),
    ('operator_publisher.py', ['_frame_id:=/camera'], 'parameter frame_id'),
    ('simulator.py', ['_follow_clock:=true', '_stamped_cmd_topic:=' + BAD], 'parameter stamped_cmd_topic'),
    ('simulator.py', ['_odom_frame:=a b'], 'parameter odom_frame'),
    ('detector.py', ['_model:=none', '_image_topic:=' + BAD], 'parameter image_topic'),
    ('robot_control.py', ['_cmd_vel_topics:=[/clock]'], 'parameter cmd_vel_topics'),
    ('robot_control.py', ['_cmd_vel_topics:=[clock]'], 'parameter cmd_vel_topics'),
    ('robot_control.py', ['__name:=bad name'], '__name:=bad name'),
    ('robot_control.py', ['cmd_vel:=' + BAD], 'cmd_vel:=' + BAD),
    ('cmd_vel_mux.py', ['_output_topic:=' + BAD], 'parameter output_topic'),
    ('drone_sim.py', ['_odom_frame:=/odom'], 'parameter odom_frame'),
    ('fingertip_trajectory.py', ['_frame_id:=a b'], 'parameter frame_id'),
    ('static_frame.py', ['_child_frame:=/camera'], 'parameter child_frame'),
]

ONE_LINE = re.compile(r': bad (parameter|name): |\[FATAL\]')


def run(index, script, args):
    node = 'bad_name_%d' % index
    argv = [sys.executable, os.path.join(SCRIPTS, script)] + args
    if not any(a.startswith('__name:=') for a in args):
        argv.append('__name:=' + node)
    try:
        proc = subprocess.run(argv, capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
    except subprocess.TimeoutExpired as exc:
        return None, 'still running after %d s:\n%s' % (RUN_TIMEOUT_S, exc.stderr or '')
    finally:
        if rospy.has_param('/' + node):
            rospy.delete_param('/' + node)
    return proc.returncode, proc.stderr + proc.stdout


def problems(code, output, what):
    lines = [line for line in output.splitlines() if ONE_LINE.search(line)]
    found = []
    if code != 2:
        found.append('exit %s' % code)
    if len(lines) != 1 or what not in lines[0]:
        found.append('%d fatal lines, wanted one naming %r: %s' % (len(lines), what, lines))
    if 'Traceback' in output:
        found.append('a traceback')
    return found


class BadNames(unittest.TestCase):

    def test_every_bad_name_ends_the_node_with_exit_2_and_one_line(self):
        with concurrent.futures.ThreadPoolExecutor(WORKERS) as pool:
            futures = [pool.submit(run, i, script, args) for i, (script, args, _) in enumerate(CASES)]
            results = [f.result() for f in futures]
        failures = []
        for (script, args, what), (code, output) in zip(CASES, results):
            found = problems(code, output, what)
            if found:
                failures.append('%s %s: %s\n%s' % (script, ' '.join(args), '; '.join(found), output[-1500:]))
        print('bad_names: %d cases, %d failed' % (len(CASES), len(failures)))
        self.assertEqual(failures, [], '\n\n'.join(failures))

    def test_a_bad_node_name_in_robot_control_launch_ends_it_with_one_line(self):
        proc = subprocess.Popen(['roslaunch', 'sk_tracking', 'robot_control.launch', 'node_name:=bad name'],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                start_new_session=True)
        output = []
        deadline = time.monotonic() + RUN_TIMEOUT_S
        try:
            for line in proc.stdout:
                output.append(line)
                if 'process has died' in line or time.monotonic() > deadline:
                    break
        finally:
            os.killpg(proc.pid, signal.SIGINT)
            try:
                output.append(proc.communicate(timeout=20)[0])
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.communicate()
        text = ''.join(output)
        died = [line for line in text.splitlines() if 'process has died' in line]
        self.assertTrue(died and 'exit code 2' in died[0], text[-3000:])
        lines = [line for line in text.splitlines() if ONE_LINE.search(line)]
        self.assertEqual(len(lines), 1, text[-3000:])
        self.assertIn('__name:=bad name', lines[0])
        self.assertNotIn('Traceback', text)


if __name__ == '__main__':
    rospy.init_node('bad_names_test')
    rostest.rosrun('sk_tracking', 'bad_names', BadNames, sys.argv)
