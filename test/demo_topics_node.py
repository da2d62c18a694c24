#!/usr/bin/env python3
"""The movers' default topics differ and /alarm answers a late `rostopic echo -n1` at once."""

import subprocess
import time
import unittest

import rosgraph
import rospy
import rostest
from ros_helpers import DEADLINE_S, wait_for

#: node -> the Twist topic it drives by default (its own, never the global /cmd_vel).
MOVERS = {'/fall_detector': '/fall/cmd_vel', '/rccar_movement': '/rccar/cmd_vel',
          '/drone_control': '/drone/cmd_vel'}


def published_by():
    """{node: set of topics it publishes}, from the master."""
    publishers, _subscribers, _services = rosgraph.Master('/demo_topics').getSystemState()
    out = {}
    for topic, nodes in publishers:
        for node in nodes:
            out.setdefault(node, set()).add(topic)
    return out


class DemoTopics(unittest.TestCase):

    def test_movers_publish_distinct_own_cmd_vel_topics(self):
        state = wait_for(published_by, lambda s: all(topic in s.get(node, ()) for node, topic in MOVERS.items()),
                         what='every mover publishing its own cmd_vel topic')
        for node in MOVERS:
            self.assertNotIn('/cmd_vel', state[node], node)
        self.assertEqual(len(set(MOVERS.values())), len(MOVERS))

    def test_drone_sim_odom_is_its_own(self):
        state = wait_for(published_by, lambda s: '/drone/odom' in s.get('/drone_sim', ()),
                         what='drone_sim publishing /drone/odom')
        self.assertNotIn('/odom', state['/drone_sim'])
        _pubs, subscribers, _srv = rosgraph.Master('/demo_topics').getSystemState()
        self.assertIn('/drone_sim', dict(subscribers).get('/drone/cmd_vel', []))
        self.assertNotIn('/drone_sim', dict(subscribers).get('/cmd_vel', []))

    def test_alarm_echo_returns_the_initial_inactive_state(self):
        wait_for(published_by, lambda s: '/alarm' in s.get('/fall_detector', ()), what='fall_detector on /alarm')
        started = time.monotonic()
        # Without the initial latched message this blocks until the first fall (never here).
        out = subprocess.run(['rostopic', 'echo', '-n1', '/alarm'], capture_output=True, text=True,
                             timeout=DEADLINE_S)
        rospy.loginfo('rostopic echo -n1 /alarm took %.1f s', time.monotonic() - started)
        self.assertEqual(out.returncode, 0, out.stderr)
        self.assertIn('active: False', out.stdout)
        self.assertIn('frequency_hz: 0.0', out.stdout)

    def test_drone_sim_refuses_an_absolute_frame_naming_it(self):
        for arg, name in (('_odom_frame:=/odom', 'odom_frame'), ('_base_frame:=/base_link', 'base_frame')):
            out = subprocess.run(['rosrun', 'sk_tracking', 'drone_sim.py', '__name:=bad_drone_sim_' + name, arg],
                                 capture_output=True, text=True, timeout=DEADLINE_S)
            self.assertEqual(out.returncode, 2, out.stdout + out.stderr)
            self.assertIn('parameter %s' % name, out.stdout + out.stderr)
            self.assertNotIn('Traceback', out.stdout + out.stderr)


if __name__ == '__main__':
    rospy.init_node('demo_topics')
    rostest.rosrun('sk_tracking', 'demo_topics', DemoTopics)
