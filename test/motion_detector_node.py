#!/usr/bin/env python3
"""rostest node for the motion detector: trains a small motion bundle on generated data,
starts ``motion_detector.py`` with it and plays Holistic frames at 30 Hz.

What is synthetic: the hand shape (``motion_synthetic.synthetic_hand``), the performed
paths and the training takes the generator starts from. What is real: ROS, the node,
its bundle loading and the Gesture messages.

Private parameter ``mode``: ``sequence`` (three performed motions between rests give
exactly three Gesture messages with the right names and actions; nothing while the hand
is still; malformed messages dropped; an empty Gesture when the hand is gone) or
``bad_param`` (exit code 2 with the parameter named).
"""

import os
import shutil
import subprocess
import sys
import tempfile
import threading
import unittest

import numpy as np
import rospkg
import rospy
import rostest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
import motion_models as mm  # noqa: E402  (test helpers beside this file)
import motion_synthetic as ms  # noqa: E402
from ros_helpers import publish_taken, wait_for  # noqa: E402

from sk_tracking import motion  # noqa: E402
from sk_tracking.learning.bundle import Bundle  # noqa: E402
from sk_tracking.learning.models_folder import models_dir  # noqa: E402
from sk_tracking.msg import Gesture, Holistic  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402

LAYOUT = Layout(('right_hand', 'left_hand'))
PKG = rospkg.RosPack().get_path('sk_tracking')


def start_node(*params):
    script = os.path.join(PKG, 'scripts', 'motion_detector.py')
    return subprocess.Popen([sys.executable, script, '__name:=motion_detector'] + list(params),
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def holistic(stamp_s, hand=None):
    h_key, present = LAYOUT.pack({'right_hand': hand, 'left_hand': None})
    msg = Holistic()
    msg.header.stamp = rospy.Time.from_sec(1000.0 + stamp_s)
    msg.parts, msg.present, msg.H_Key = list(LAYOUT.parts), present, h_key.tolist()
    msg.width, msg.height = 640, 480
    return msg


class MotionSequenceTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.data_dir = tempfile.mkdtemp(prefix='sk_tracking_motion_')
        result = mm.train_on(mm.seed_recordings(ms.synthetic_hand()))[0]
        result.settings['motion'] = {'window_s': motion.DEFAULT_WINDOW_S, 'n_frames': motion.DEFAULT_N_FRAMES}
        Bundle.from_training(result).save(os.path.join(models_dir(cls.data_dir), 'moves'))
        cls.proc = start_node('_model:=moves', '_data_dir:=' + cls.data_dir,
                              '_actions:=' + os.path.join(PKG, 'config', 'motion_actions.yaml'))

    @classmethod
    def tearDownClass(cls):
        if cls.proc.poll() is None:
            cls.proc.terminate()
            cls.proc.wait(10)
        shutil.rmtree(cls.data_dir, ignore_errors=True)

    def test_three_performed_motions_give_exactly_three_gestures(self):
        got, lock = [], threading.Lock()

        def on_gesture(msg):
            with lock:
                got.append((msg.header.stamp.to_sec() - 1000.0, msg.name, msg.action, msg.probability, msg.source))
        gesture_sub = rospy.Subscriber('gesture', Gesture, on_gesture, queue_size=100)
        pub = rospy.Publisher('H_Topic', Holistic, queue_size=100)

        def connected():
            if self.proc.poll() is not None:
                self.fail('the node ended: %s' % self.proc.stdout.read())
            return pub.get_num_connections(), gesture_sub.get_num_connections()
        wait_for(connected, lambda got: min(got) > 0, timeout_s=60,
                 what='the motion detector connected (H_Topic, gesture)')
        kinds = ['swipe_left', 'circle_cw', 'swipe_up']
        frames, stamps, spans = ms.sequence(kinds, ms.synthetic_hand(0.07), rest_s=2.0, lead_s=2.0,
                                            rng=np.random.default_rng(17))
        rate = rospy.Rate(30)
        bad = holistic(0.0, frames[0])
        bad.H_Key = bad.H_Key[:-3]  # malformed: the wrong length for its parts
        # Each frame goes once the node has taken the previous one in: a busy machine then
        # slows the take down but drops none of it (the windows follow the frames' stamps).
        for i, (stamp, hand) in enumerate(zip(stamps, frames)):
            publish_taken(pub, holistic(stamp, hand), '/motion_detector')
            if i == 10:
                publish_taken(pub, bad, '/motion_detector')
            rate.sleep()

        # The hand leaves: an empty Gesture per frame, so robot control stops. The node
        # answers in order, so once those are in, every gesture of the take is in too.
        t_end = stamps[-1]
        for k in range(3):
            publish_taken(pub, holistic(t_end + (k + 1) / 30.0, None), '/motion_detector')
            rate.sleep()

        def received():
            with lock:
                return [g for g in got if g[0] <= t_end + 1e-6], [g for g in got if g[0] > t_end + 1e-6]
        during, after = wait_for(received, lambda got: len(got[1]) >= 3,
                                 what='an empty gesture for each of the 3 frames without a hand (take, after)')
        self.assertEqual({(g[1], g[2]) for g in after}, {('', '')})
        self.assertEqual([g[1] for g in during], kinds, during)
        self.assertEqual([g[2] for g in during], ['LEFT', 'STOP', 'GO'])
        self.assertTrue(all(g[3] >= 0.8 and g[4] == 'moves' for g in during), during)
        for (kind, first, last), g in zip(spans, during):
            self.assertGreaterEqual(g[0], stamps[last] - 0.05, 'fired before %s ended' % kind)
            self.assertLess(g[0], stamps[last] + 1.0)
        # Still at the start: nothing before the first motion began.
        self.assertGreater(during[0][0], stamps[spans[0][1]])
        self.assertIsNone(self.proc.poll(), 'the node died on the malformed message')


class MotionBadParamTest(unittest.TestCase):

    def run_node(self, *params):
        proc = start_node(*params)
        out, _ = proc.communicate(timeout=60)
        if rospy.has_param('/motion_detector'):
            rospy.delete_param('/motion_detector')
        return proc.returncode, out

    def test_bad_parameters_end_the_node_with_code_2_naming_them(self):
        data_dir = tempfile.mkdtemp(prefix='sk_tracking_motion_bad_')
        try:
            for params, text in [
                    ((), 'parameter model is required'),
                    (('_model:=nothing',), 'no such bundle'),
                    (('_model:=x', '_threshold:=1.5'), 'parameter threshold must be <= 1'),
                    (('_model:=x', '_hand:=third'), 'parameter hand must be one of'),
                    (('_model:=x', '_refractory_s:=-1'), 'parameter refractory_s must be >= 0')]:
                code, out = self.run_node('_data_dir:=' + data_dir, *params)
                self.assertEqual(code, 2, out)
                self.assertIn(text, out)
        finally:
            shutil.rmtree(data_dir, ignore_errors=True)


if __name__ == '__main__':
    rospy.init_node('motion_detector_test')
    mode = rospy.get_param('~mode', 'sequence')
    case = {'sequence': MotionSequenceTest, 'bad_param': MotionBadParamTest}[mode]
    rostest.rosrun('sk_tracking', 'motion_' + mode, case)
