#!/usr/bin/env python3
"""rostest node: the detector and the motion detector refuse action maps that would not do
what they say, at start-up, with exit code 2 and the reason (issue #17).

Bundles: the detector's is the GO/STOP model of the fault tests (synthetic poses); the
motion detector's is trained on generated swipes and circles (as motion_sequence.test).
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
import motion_models as mm  # noqa: E402  (test helpers beside this file)
import motion_synthetic as ms  # noqa: E402
from faults_replay_node import MODEL, SCRIPTS, train_bundle  # noqa: E402

from sk_tracking import motion  # noqa: E402
from sk_tracking.learning.bundle import Bundle  # noqa: E402
from sk_tracking.learning.models_folder import models_dir  # noqa: E402

START_TIMEOUT_S = 90  # generous: the machine is shared; a good map never ends the node

BILLION_LAUGHS = '\n'.join(
    ['l0: &l0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    + ['l%d: &l%d [%s]' % (i, i, ', '.join(['*l%d' % (i - 1)] * 9)) for i in range(1, 10)]
    + ['mapping: *l9']) + '\n'


class ActionMapClassesTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.data_dir = tempfile.mkdtemp(prefix='sk_action_map_')
        train_bundle(cls.data_dir)  # classes GO, STOP
        result = mm.train_on(mm.seed_recordings(ms.synthetic_hand()))[0]
        result.settings['motion'] = {'window_s': motion.DEFAULT_WINDOW_S, 'n_frames': motion.DEFAULT_N_FRAMES}
        Bundle.from_training(result).save(os.path.join(models_dir(cls.data_dir), 'moves'))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.data_dir, ignore_errors=True)

    def write_map(self, name, text):
        path = os.path.join(self.data_dir, name)
        with open(path, 'w') as f:
            f.write(text)
        return path

    def run_node(self, script, name, *params):
        """(exit code, output, seconds) of a node run that is expected to end by itself."""
        started = time.monotonic()
        proc = subprocess.Popen([sys.executable, os.path.join(SCRIPTS, script), '__name:=' + name]
                                + list(params), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            out, _ = proc.communicate(timeout=START_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
            self.fail('%s did not end with the bad map:\n%s' % (script, out[-2000:]))
        finally:
            if rospy.has_param('/' + name):
                rospy.delete_param('/' + name)
        return proc.returncode, out, time.monotonic() - started

    def run_detector(self, actions):
        return self.run_node('detector.py', 'map_detector', '_model:=' + MODEL, '_data_dir:=' + self.data_dir,
                             '_actions:=' + actions)

    def assert_refused(self, result, *texts):
        code, out, _ = result
        self.assertEqual(code, 2, out[-2000:])
        for text in texts:
            self.assertIn(text, out)
        self.assertNotIn('Traceback', out)

    def test_detector_refuses_a_class_the_model_does_not_have(self):
        path = self.write_map('typo.yaml', 'mapping:\n  GO: {action: GO}\n  STPO: {action: STOP}\n')
        self.assert_refused(self.run_detector(path), "parameter actions: the map has class(es) STPO that the "
                            "model does not have; the model's classes: GO, STOP")

    def test_detector_refuses_a_class_given_twice(self):
        path = self.write_map('twice.yaml', 'mapping:\n  GO: {action: GO}\n  STOP: {action: STOP}\n'
                                            '  GO: {action: BACK}\n')
        self.assert_refused(self.run_detector(path), "twice.yaml: line 4: key 'GO' appears twice")

    def test_detector_refuses_a_class_yaml_reads_as_a_boolean(self):
        path = self.write_map('bool.yaml', 'mapping:\n  GO: {action: GO}\n  NO: {action: STOP}\n')
        self.assert_refused(self.run_detector(path), 'bool.yaml: line 3: key NO reads as a boolean')

    def test_detector_refuses_billion_laughs_at_once(self):
        path = self.write_map('laughs.yaml', BILLION_LAUGHS)
        result = self.run_detector(path)
        self.assert_refused(result, 'laughs.yaml: line 1: anchor &l0: anchors and aliases are not allowed')
        self.assertLess(len(result[1]), 5000, 'the error printed the expanded value')
        self.assertLess(result[2], 30.0, 'start-up took as long as expanding the aliases')

    def test_motion_detector_refuses_a_class_the_model_does_not_have(self):
        path = self.write_map('motion_typo.yaml', 'mapping:\n  swipe_left: {action: LEFT}\n'
                                                  '  swipe_sideways: {action: RIGHT}\n')
        self.assert_refused(
            self.run_node('motion_detector.py', 'map_motion_detector', '_model:=moves',
                          '_data_dir:=' + self.data_dir, '_actions:=' + path),
            'parameter actions: the map has class(es) swipe_sideways that the model does not have; '
            "the model's classes: ", 'circle_cw', 'swipe_left')


if __name__ == '__main__':
    rospy.init_node('action_map_classes_test')
    rostest.rosrun('sk_tracking', 'action_map_classes', ActionMapClassesTest)
