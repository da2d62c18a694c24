#!/usr/bin/env python3
"""rostest node for the trainer: writes a dataset, runs ``trainer.py`` on it, checks that it
exits 0 with a loadable bundle and report, and exits 2 naming a bad parameter."""

import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rospy
import rostest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
import synthetic  # noqa: E402  (test helper beside this file)

from sk_tracking.learning.bundle import load  # noqa: E402


def run_trainer(*params):
    script = os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts', 'trainer.py')
    try:
        proc = subprocess.run([sys.executable, script, '__name:=trainer'] + list(params), capture_output=True,
                              text=True, timeout=120)
    finally:
        # _name:=value parameters stay on the parameter server; the next run starts clean.
        if rospy.has_param('/trainer'):
            rospy.delete_param('/trainer')
    return proc.returncode, proc.stdout + proc.stderr


class TrainerTest(unittest.TestCase):

    def setUp(self):
        self.data_dir = tempfile.mkdtemp(prefix='sk_tracking_trainer_')
        synthetic.write_project(self.data_dir, n_sources=3)

    def tearDown(self):
        shutil.rmtree(self.data_dir, ignore_errors=True)

    def test_trains_from_a_csv_saves_the_bundle_and_exits(self):
        code, out = run_trainer('_csv:=demo.csv', '_data_dir:=' + self.data_dir, '_algorithms:=lr,rc',
                                '_report_json:=report.json')
        self.assertEqual(code, 0, out)
        bundle = load('demo', self.data_dir)
        with open(os.path.join(self.data_dir, 'report.json')) as f:
            report = json.load(f)
        self.assertEqual(bundle.metrics['algorithm'], report['chosen'])
        self.assertEqual(bundle.metrics['split'], 'grouped')
        self.assertIn('chosen %s' % report['chosen'], out)

    def test_rows_holding_nobody_refuse_the_dataset_unless_drop_empty(self):
        from sk_tracking.data.dataset_writer import save_dataset
        X, y = synthetic.rows(synthetic.POSE, per_class=10)
        X = X.copy()
        X[3] = 0.0  # nobody found in that frame
        save_dataset(os.path.join(self.data_dir, 'nb.csv'), X, y, synthetic.POSE)
        args = ('_csv:=nb.csv', '_data_dir:=' + self.data_dir, '_algorithms:=lr', '_parts:=pose')
        code, out = run_trainer(*args)
        self.assertEqual(code, 1, out)
        self.assertIn('line 5: nobody found', out)
        code, out = run_trainer(*(args + ('_drop_empty:=true',)))
        self.assertEqual(code, 0, out)
        self.assertIn('dropped 1 rows in which nobody was found', out)

    def test_bad_parameter_ends_it_with_code_2(self):
        code, out = run_trainer('_csv:=demo.csv', '_data_dir:=' + self.data_dir, '_algorithms:=svm')
        self.assertEqual(code, 2, out)
        self.assertIn('parameter algorithms', out)
        code, out = run_trainer('_data_dir:=' + self.data_dir)
        self.assertEqual(code, 2, out)
        self.assertIn('parameter csv is required', out)

    def test_outputs_outside_the_data_dir_or_unwritable_end_it_with_code_2_before_training(self):
        outside = os.path.join(os.path.dirname(self.data_dir), os.path.basename(self.data_dir) + '_outside')
        code, out = run_trainer('_csv:=demo.csv', '_data_dir:=' + self.data_dir, '_algorithms:=lr',
                                '_out:=../%s/x' % os.path.basename(outside))
        self.assertEqual(code, 2, out)
        self.assertIn('parameter out', out)
        self.assertIn('outside the data directory', out)
        self.assertFalse(os.path.exists(outside), 'nothing may be written outside the data directory')
        os.makedirs(os.path.join(self.data_dir, 'report_dir'))
        code, out = run_trainer('_csv:=demo.csv', '_data_dir:=' + self.data_dir, '_algorithms:=lr',
                                '_report_json:=report_dir')
        self.assertEqual(code, 2, out)
        self.assertIn('parameter report_json', out)
        code, out = run_trainer('_csv:=demo.csv', '_data_dir:=' + self.data_dir, '_algorithms:=lr',
                                '_confusion_png:=/nonexistent/x.png')
        self.assertEqual(code, 2, out)
        self.assertIn('parameter confusion_png', out)
        self.assertFalse(os.path.exists(os.path.join(self.data_dir, 'models')), 'no bundle after a refused path')
        self.assertNotIn('Traceback', out)

    def test_missing_csv_ends_it_with_code_1(self):
        code, out = run_trainer('_csv:=none.csv', '_data_dir:=' + self.data_dir)
        self.assertEqual(code, 1, out)
        self.assertIn('no such file', out)


if __name__ == '__main__':
    rospy.init_node('trainer_test')
    rostest.rosrun('sk_tracking', 'detector_trainer', TrainerTest)
