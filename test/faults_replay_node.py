#!/usr/bin/env python3
"""Landmark replay for the fault rostests, and the helpers those tests share.

Run as a node: publishes Holistic frames of the synthetic "GO" person (pose present,
hands absent) on ``H_Topic`` at ``~rate_hz`` (default 30), labelled ``~name`` (default
""), so a detector with the bundle from :func:`train_bundle` says GO and robot control
drives. It stands in for the holistic publisher where MediaPipe's CPU cost is not the
point (kills, restarts, two hosts, soak).

Imported: :func:`train_bundle`, :func:`go_frame`, :class:`Node` (a script run as a
process that can be killed with a real signal and started again), :func:`wait_until`,
:class:`RosoutWatcher`.
"""

import os
import signal
import subprocess
import sys
import threading
import time

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
ROOT = os.path.dirname(HERE)
SCRIPTS = os.path.join(ROOT, 'scripts')

import synthetic  # noqa: E402  (test helper beside this file)

from sk_tracking.perception.layout import Layout  # noqa: E402

LAYOUT = Layout(('right_hand', 'left_hand', 'pose'))
CLASSES = ('GO', 'STOP')
ACTIONS_YAML = 'mapping:\n  GO: {action: GO, min_probability: 0.5}\n  STOP: {action: STOP, min_probability: 0.5}\n'
MODEL = 'faults'


def go_pose():
    """The (33, 4) pose of the synthetic GO person (the template the bundle learned)."""
    return synthetic.templates(synthetic.POSE, CLASSES)['GO'].reshape(33, 4)


def go_frame(seq, name='', stamp=None):
    """A Holistic message of the GO person; ``seq`` goes into header.seq."""
    import rospy
    from sk_tracking.msg import Holistic
    h_key, present = LAYOUT.pack({'pose': go_pose()})
    msg = Holistic()
    msg.header.seq = seq
    msg.header.stamp = stamp if stamp is not None else rospy.Time.now()
    msg.header.frame_id = 'camera'
    msg.parts, msg.present, msg.H_Key = list(LAYOUT.parts), present, h_key.tolist()
    msg.Name = name
    msg.width, msg.height = 640, 480
    return msg


def train_bundle(data_dir):
    """Trains the GO/STOP bundle on synthetic poses into ``data_dir``; returns the actions YAML path."""
    from sk_tracking.learning.bundle import Bundle
    from sk_tracking.learning.models_folder import models_dir
    from sk_tracking.learning.training import train
    result = train(synthetic.dataset(classes=CLASSES, per_class=30), algorithms='lr', cv_folds=0)
    Bundle.from_training(result).save(os.path.join(models_dir(data_dir), MODEL))
    path = os.path.join(data_dir, 'actions.yaml')
    with open(path, 'w') as f:
        f.write(ACTIONS_YAML)
    return path


def detector_args(data_dir, actions):
    return ['_model:=' + MODEL, '_data_dir:=' + data_dir, '_actions:=' + actions, '_smoothing_frames:=1',
            '_threshold:=0.5']


def wait_until(predicate, timeout_s, period_s=0.01):
    """Polls ``predicate`` until true (returns its value) or ``timeout_s`` passes (returns None)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(period_s)
    return None


class Node:
    """A node script run as its own process under the current ROS master.

    Args:
        script: path of the executable, or a name under ``scripts/``.
        name: the node name (``__name:=``).
        args: extra command-line arguments (``_param:=value``, remaps).
        log_dir: where its output goes (``<name>.log``).
        env: extra environment variables.
        prefix: command prefix (e.g. ``ip netns exec NS``).
    """

    def __init__(self, script, name, args=(), log_dir='/tmp', env=None, prefix=()):
        self.script = script if os.path.isabs(script) else os.path.join(SCRIPTS, script)
        self.name = name
        self.args = list(args)
        self.log_path = os.path.join(log_dir, name + '.log')
        self.env = dict(os.environ, **(env or {}))
        self.prefix = list(prefix)
        self.proc = None
        self.starts = 0

    def start(self):
        log = open(self.log_path, 'a')
        self.proc = subprocess.Popen(self.prefix + [sys.executable, self.script, '__name:=' + self.name] + self.args,
                                     stdout=log, stderr=subprocess.STDOUT, env=self.env)
        log.close()
        self.starts += 1
        return self

    def alive(self):
        return self.proc is not None and self.proc.poll() is None

    def kill(self, sig=signal.SIGKILL):
        """Sends ``sig`` to the process and waits for its end; returns the exit code."""
        if self.alive():
            self.proc.send_signal(sig)
        return self.proc.wait(20) if self.proc is not None else None

    def stop(self):
        if self.alive():
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(10)

    def output(self):
        try:
            with open(self.log_path) as f:
                return f.read()
        except OSError:
            return ''


class RosoutWatcher:
    """Collects /rosout records (node name, level, text) from every node."""

    def __init__(self):
        import rospy
        from rosgraph_msgs.msg import Log
        self.lock = threading.Lock()
        self.records = []
        self.sub = rospy.Subscriber('/rosout', Log, self._on_log, queue_size=1000)

    def _on_log(self, msg):
        with self.lock:
            self.records.append((msg.name, msg.level, msg.msg))

    def matching(self, node, text):
        with self.lock:
            return [r for r in self.records if r[0].rstrip('/').endswith(node) and text in r[2]]


def main():
    import rospy
    from sk_tracking.msg import Holistic
    rospy.init_node('faults_replay')
    rate_hz = float(rospy.get_param('~rate_hz', 30.0))
    name = str(rospy.get_param('~name', ''))
    pub = rospy.Publisher('H_Topic', Holistic, queue_size=10)
    rate = rospy.Rate(rate_hz)
    seq = 0
    while not rospy.is_shutdown():
        pub.publish(go_frame(seq, name))
        seq += 1
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break


if __name__ == '__main__':
    main()
