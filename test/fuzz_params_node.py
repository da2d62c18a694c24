#!/usr/bin/env python3
"""rostest node: every node, started with random values for its parameters, ends in exit 0 or 2
with at most one fatal line, or runs with none; never a traceback, never a hang (issue #26).

The parameters of each node are the ones it reads (each node is run once under
fuzz_probe.py with its fixed arguments, a run that must itself be clean). Then
``~cases_per_node`` seeded cases per node each set one to three of them (fuzz_nodes.LEFT_ALONE
aside) to values from fuzz_nodes.HOSTILE. A run that is still going once the node is
registered and ``GRACE_S`` more have passed must have logged no fatal line ("a fatal
line, then the node keeps running" was the trial's finding) and must end on SIGINT.
The seed is ``~seed`` (default 26) or the environment's ``SK_FUZZ_SEED``; the failures
name it and each case's arguments.
"""

import concurrent.futures
import os
import random
import shutil
import sys
import tempfile
import unittest

import rospy
import rostest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
import fuzz_nodes  # noqa: E402

GRACE_S = 3.0       # after registering: long enough for a refused topic's FATAL line (well under 1 s here)
DEADLINE_S = 60.0   # to register or end, on a busy machine
WORKERS = 3


def run_case(index, script, fixed, settings, log_dir):
    args = fixed + ['_%s:=%s' % (name, value) for name, value in settings]
    run = fuzz_nodes.Run(script, 'fuzz%d' % index, '/fuzz%d' % index, args, log_dir)
    ended = run.wait_up_or_ended(GRACE_S, DEADLINE_S)
    if not ended and run.fatal_lines():
        # A node that said FATAL must end, but it may say so late (motion_detector loads its
        # model after registering, seconds on a busy machine) and take a moment to exit: wait
        # for the end with the generous deadline, not the grace.
        ended = run.wait_ended(DEADLINE_S)
    fatal_while_running = [] if ended else run.fatal_lines()
    hang = run.stop()
    problems = []
    if ended and run.code not in (0, 2):
        problems.append('exit %s' % run.code)
    if fatal_while_running:
        problems.append('still running after its fatal line(s) %s' % fatal_while_running)
    if len(run.fatal_lines()) > 1:
        problems.append('%d fatal lines' % len(run.fatal_lines()))
    if ended and run.code == 2 and not run.fatal_lines():
        problems.append('exit 2 without a fatal line')
    if run.tracebacks():
        problems.append('a traceback')
    if hang:
        problems.append(hang)
    return problems, run.output()


class FuzzParams(unittest.TestCase):

    def test_random_parameters_end_every_node_cleanly_or_leave_it_running_cleanly(self):
        seed = int(os.environ.get('SK_FUZZ_SEED', rospy.get_param('~seed', 26)))
        per_node = int(rospy.get_param('~cases_per_node', 3))
        log_dir = tempfile.mkdtemp(prefix='sk_fuzz_params_')
        try:
            nodes = fuzz_nodes.prepare(log_dir)
            with concurrent.futures.ThreadPoolExecutor(WORKERS) as pool:
                probes = {script: pool.submit(fuzz_nodes.parameters_of, script, fixed, log_dir, i)
                          for i, (script, fixed) in enumerate(sorted(nodes.items()))}
                probed = {script: future.result() for script, future in probes.items()}
            failures = ['%s with its fixed arguments %s: %s\n%s' % (script, nodes[script], '; '.join(problems),
                                                                     output[-1500:])
                        for script, (_, problems, output) in sorted(probed.items()) if problems]
            rng = random.Random(seed)
            cases = []
            for script in sorted(nodes):
                names = [n for n in probed[script][0] if not fuzz_nodes.LEFT_ALONE.search(n)]
                if not names:
                    continue
                for _ in range(per_node):
                    chosen = rng.sample(names, min(len(names), rng.randint(1, 3)))
                    cases.append((script, [(n, rng.choice(fuzz_nodes.HOSTILE)) for n in chosen]))
            with concurrent.futures.ThreadPoolExecutor(WORKERS) as pool:
                futures = [pool.submit(run_case, i, script, nodes[script], settings, log_dir)
                           for i, (script, settings) in enumerate(cases)]
                results = [f.result() for f in futures]
            for (script, settings), (problems, output) in zip(cases, results):
                if problems:
                    failures.append('%s %s: %s\n%s' % (script, ' '.join("_%s:=%s" % (n, v[:60]) for n, v in settings),
                                                       '; '.join(problems), output[-1500:]))
            print('fuzz_params: seed %d, %d nodes, %d cases, %d failed' % (seed, len(nodes), len(cases),
                                                                          len(failures)))
            self.assertEqual(failures, [], 'seed %d:\n\n%s' % (seed, '\n\n'.join(failures)))
        finally:
            shutil.rmtree(log_dir, ignore_errors=True)


if __name__ == '__main__':
    rospy.init_node('fuzz_params_test')
    rostest.rosrun('sk_tracking', 'fuzz_params', FuzzParams, sys.argv)
