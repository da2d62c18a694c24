"""Helpers for rostests that run the detector on a synthetic pose model: train and save it,
start detector.py with it, and stream one Holistic frame at a fixed rate."""

import os
import subprocess
import sys
import threading
import time

import numpy as np
import rospkg
import rospy

import synthetic
from sk_tracking.learning.bundle import Bundle
from sk_tracking.learning.models_folder import models_dir
from sk_tracking.learning.training import train
from sk_tracking.msg import Holistic
from sk_tracking.perception.landmark_detector import Detection
from sk_tracking.ros.convert import to_holistic

SCRIPTS = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts')


def start_detector(data_dir, log, *params):
    """Trains a model on synthetic poses (classes GO, LEFT, STOP) into ``data_dir`` as
    ``poses`` and starts detector.py on it (node name ``detector``), output to ``log``."""
    Bundle.from_training(train(synthetic.dataset(per_class=20), algorithms='lr')).save(
        os.path.join(models_dir(data_dir), 'poses'))
    return subprocess.Popen([sys.executable, os.path.join(SCRIPTS, 'detector.py'), '__name:=detector',
                             '_model:=poses', '_data_dir:=' + data_dir] + list(params),
                            stdout=log, stderr=subprocess.STDOUT)


def pose_frame(cls='GO'):
    """A callable giving a Holistic message of one fixed frame of ``cls`` (same probability each time)."""
    template = synthetic.templates(synthetic.POSE, ('GO', 'LEFT', 'STOP'))[cls]
    row = template + np.random.default_rng(0).normal(0, 0.003, template.shape)
    return lambda: to_holistic(synthetic.POSE, Detection(synthetic.POSE.unpack(row), 640, 480, 0.0),
                               rospy.Time.now())


class Streamer:
    """Publishes the message ``make()`` builds on ``topic`` at ``rate_hz`` from a thread, until stopped."""

    def __init__(self, topic, make, rate_hz=20.0):
        self.pub = rospy.Publisher(topic, Holistic, queue_size=10)
        self.make, self.period_s = make, 1.0 / rate_hz
        self.running = threading.Event()
        self.running.set()
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def _loop(self):
        while self.running.is_set() and not rospy.is_shutdown():
            self.pub.publish(self.make())
            time.sleep(self.period_s)

    def stop(self):
        self.running.clear()
        self.thread.join()
