"""What the node fuzz tests share (fuzz_params.test, fuzz_messages.test; issue #26).

- :data:`NODES`: every script in ``scripts/`` that is a node, with the fixed arguments
  it needs to start at all (a model, a source, a config) and the parameters the fuzz
  leaves alone (file paths and sources: other tests own them; a window would need a
  display);
- :func:`parameters_of`: the parameters a node reads, found by running it once under
  ``fuzz_probe.py`` (which records every ``~name`` it asks the parameter server for);
- :class:`Run`: a node as a process with its log, ``fatal_lines``, ``tracebacks``,
  started in a namespace of its own and ended with SIGINT (a hang is reported);
- :data:`HOSTILE`: command-line values of every kind a YAML parameter can be.
"""

import os
import re
import signal
import subprocess
import sys
import tempfile
import time

import rosgraph
import rospkg

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
PACKAGE = rospkg.RosPack().get_path('sk_tracking')
SCRIPTS = os.path.join(PACKAGE, 'scripts')
PROBE = os.path.join(HERE, 'fuzz_probe.py')

#: Scripts that are not nodes (a recorder wrapper, a tool, a description writer).
NOT_NODES = ('bag_recorder.py', 'dynparam.py', 'robot_description.py')

#: Parameters no fuzz case sets: paths, sources and files (the file-reading tests own them),
#: a window (no display here), the launch-ending switches.
LEFT_ALONE = re.compile(r'(^|_)(dir|out|csv|json|png|config|path|project|model|actions|performance|source|'
                        r'webcam|display|end_launch|end_launch_after|sha256|bag)($|_)|^robot_config$')

#: Lines that count as fatal: build_or_exit's and init_node's, and rospy's FATAL.
FATAL = re.compile(r': bad (parameter|name): |\[FATAL\]')

HOSTILE = [
    '.inf', '-.inf', '.nan', '-1', '0', '-0.0', '1', '0.5', '2.5', '1e308', '-1e308', '1e-320',
    '123456789012345678901234567890', '2147483648', "''", '""', "' '", '[]', '{}', '[1, 2, 3]', '[[], {}]',
    '{a: 1}', 'true', 'false', 'null', 'bad topic!', '/camera', '~x', 'a b', 'x' * 3000, '"a\\0b"',
    '"\\u00e9\\u2603"', "'1e400'", "'nan'", "'-1'", 'enable', 'disable', 'pose', 'right_hand', 'GO',
    '"1,2,3,4"', '"0,0,0,0"', 'H_Topic', '/clock',
]


#: Nodes whose run with their fixed arguments ends so (no motion bundle is made here).
FIXED_EXIT = {'motion_detector.py': 2}


def node_scripts():
    return sorted(f for f in os.listdir(SCRIPTS) if f.endswith('.py') and f not in NOT_NODES)


def prepare(data_dir):
    """Files the nodes need to start (a bundle, an action map, an image folder); returns NODES."""
    import cv2
    import numpy as np
    from faults_replay_node import detector_args, train_bundle
    actions = train_bundle(data_dir)
    images = os.path.join(data_dir, 'images')
    os.makedirs(images, exist_ok=True)
    for i in range(3):
        cv2.imwrite(os.path.join(images, '%d.png' % i), np.zeros((96, 128, 3), np.uint8))
    import synthetic
    csv = synthetic.write_project(data_dir, 'fuzz_train', per_class=10)
    arm = os.path.join(PACKAGE, 'config', 'arm_poses.yaml')
    perception = ['_source:=' + images, '_solution:=pose', '_loop:=true', '_rate_hz:=5']
    fixed = {
        'holistic_publisher.py': perception,
        'operator_publisher.py': perception,
        'detector.py': detector_args(data_dir, actions),
        'arm_poses.py': ['_config:=' + arm],
        'listener.py': ['_data_dir:=' + data_dir, '_project:=fuzz'],
        'trainer.py': ['_data_dir:=' + data_dir, '_csv:=' + csv, '_algorithms:=lr', '_cv_folds:=0'],
        # No motion bundle: every parameter is read and checked, then the model is missing (exit 2).
        'motion_detector.py': ['_data_dir:=' + data_dir, '_model:=none'],
        'drone_control.py': ['_data_dir:=' + data_dir],
        'simulator.py': ['_arm:=false'],
        # What sim_time.launch gives it; it puts /use_sim_time back only while it holds `value`.
        'sim_time_restore.py': ['_previous:=unset', '_value:=true'],
    }
    return {script: fixed.get(script, []) for script in node_scripts()}


class Run:
    """One node process, in namespace ``ns``, its output in a log file.

    Args:
        script: a file in scripts/. name: the node name. args: its arguments.
        log_dir: where ``<name>.log`` goes. probe_log: run under fuzz_probe.py, recording
            the parameters read into this file.
    """

    def __init__(self, script, name, ns, args, log_dir, probe_log=None):
        self.script, self.name, self.ns = script, name, ns
        self.args = list(args)
        self.log_path = os.path.join(log_dir, '%s.log' % name)
        self.full_name = '%s/%s' % (ns, name)
        env = dict(os.environ, ROS_NAMESPACE=ns)
        cmd = [sys.executable]
        if probe_log:
            cmd.append(PROBE)
            env['SK_FUZZ_PARAM_LOG'] = probe_log
        cmd += [os.path.join(SCRIPTS, script), '__name:=' + name] + self.args
        with open(self.log_path, 'w') as log:
            self.proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=env,
                                         start_new_session=True)
        self.code = None

    def alive(self):
        return self.proc.poll() is None

    def output(self):
        with open(self.log_path, errors='replace') as f:
            return f.read()

    def fatal_lines(self):
        return [line for line in self.output().splitlines() if FATAL.search(line)]

    def tracebacks(self):
        return self.output().count('Traceback')

    def registered(self):
        try:
            rosgraph.Master('/fuzz').lookupNode(self.full_name)
            return True
        except Exception:  # rosgraph.MasterError when unknown, socket errors while busy
            return False

    def wait_up_or_ended(self, grace_s, deadline_s):
        """Waits for an end, or for the node's registration and ``grace_s`` more; True if it ended."""
        deadline = time.monotonic() + deadline_s
        up_at = None
        while time.monotonic() < deadline:
            if not self.alive():
                self.code = self.proc.returncode
                return True
            if up_at is None and self.registered():
                up_at = time.monotonic()
            if up_at is not None and time.monotonic() - up_at >= grace_s:
                return False
            time.sleep(0.1)
        return not self.alive()

    def wait_ended(self, deadline_s):
        """Waits up to ``deadline_s`` for the node to end; True if it did."""
        try:
            self.code = self.proc.wait(deadline_s)
            return True
        except subprocess.TimeoutExpired:
            return False

    def stop(self, timeout_s=30.0):
        """SIGINT (as roslaunch and Ctrl-C); returns None when it ended, else 'hang' (then SIGKILL)."""
        if not self.alive():
            self.code = self.proc.returncode
            return None
        os.killpg(self.proc.pid, signal.SIGINT)
        try:
            self.code = self.proc.wait(timeout_s)
            return None
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(10)
            return 'hang: still running %.0f s after SIGINT' % timeout_s


def parameters_of(script, args, log_dir, index, grace_s=3.0, deadline_s=60.0):
    """(parameter names ``script`` reads, problems of its clean run): one run under fuzz_probe.py."""
    names_file = tempfile.NamedTemporaryFile('w', delete=False, dir=log_dir, suffix='.names').name
    run = Run(script, 'probe%d' % index, '/probe%d' % index, args, log_dir, probe_log=names_file)
    ended = run.wait_up_or_ended(grace_s, deadline_s)
    problems = []
    expected = FIXED_EXIT.get(script, 0)
    if ended and run.code != expected:
        problems.append('exit %s with its fixed arguments' % run.code)
    hang = run.stop()
    if hang:
        problems.append(hang)
    if len(run.fatal_lines()) > (1 if expected else 0) or run.tracebacks():
        problems.append('fatal lines %s, %d tracebacks' % (run.fatal_lines(), run.tracebacks()))
    with open(names_file) as f:
        names = sorted({line.strip() for line in f if line.strip()})
    return names, problems, run.output()
