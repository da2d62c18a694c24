#!/usr/bin/env python3
"""rostest node: a bad demo-monitor parameter (a broken performance or action map) ends it with exit 2, naming it."""

import os
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rospy
import rostest

PKG = rospkg.RosPack().get_path('sk_tracking')
SCRIPT = os.path.join(PKG, 'scripts', 'demo_monitor.py')


class DemoMonitorParams(unittest.TestCase):
    def test_bad_parameters_exit_2_naming_them(self):
        broken = os.path.join(tempfile.mkdtemp(prefix='sk_monitor_'), 'perf.yaml')
        with open(broken, 'w') as f:
            f.write('video: clip.mp4\nsegments: []\n')
        actions = os.path.join(PKG, 'config', 'demo_actions.yaml')
        performance = os.path.join(PKG, 'config', 'demo_performance.yaml')
        bad = [('performance', ['_performance:=/no/such/performance.yaml', '_actions:=' + actions]),
               ('performance', ['_performance:=' + broken, '_actions:=' + actions]),
               ('actions', ['_performance:=' + performance, '_actions:=/no/such/actions.yaml']),
               ('idle_end_s', ['_idle_end_s:=0']),
               ('idle_end_s', ['_idle_end_s:=inf'])]
        for i, (name, params) in enumerate(bad):
            with self.subTest(parameter=name, params=params):
                proc = subprocess.run([sys.executable, SCRIPT, '__name:=bad_monitor_%d' % i,
                                       '_out_dir:=' + tempfile.mkdtemp()] + params,
                                      capture_output=True, text=True, timeout=60)
                self.assertEqual(proc.returncode, 2, proc.stdout + proc.stderr)
                self.assertIn('parameter %s' % name, proc.stderr)
                self.assertNotIn('Traceback', proc.stderr)


if __name__ == '__main__':
    rospy.init_node('demo_monitor_params_test')
    rostest.rosrun('sk_tracking', 'demo_monitor_params', DemoMonitorParams, sys.argv)
