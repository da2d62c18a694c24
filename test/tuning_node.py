#!/usr/bin/env python3
"""rostest node: live tuning changes behaviour without a restart.

Robot control: a lower speed set with the dynparam tool lowers the Twist's linear.x; a
speed and a limit above the configured maximum are clamped to it (the bounds dynparam
shows are the configured ones); NaN is refused, infinity clamped. Detector (started here with a model
trained on synthetic poses): a threshold above the gesture's probability stops the
gesture, a lower one brings it back. Hand follower: with every gain 0 the pan-tilt holds
still; a pan gain moves it towards the hand; gain 0 again holds it.
"""

import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import dynamic_reconfigure.client
import numpy as np
import rospy
import rostest
from sensor_msgs.msg import JointState

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from cmd_vel_probe import GestureSender, TwistProbe  # noqa: E402
from pose_stream import SCRIPTS, Streamer, pose_frame, start_detector  # noqa: E402
from ros_helpers import DEADLINE_S, Collector, wait_for, wait_for_connections  # noqa: E402

from sk_tracking.msg import Gesture  # noqa: E402
from sk_tracking.perception.landmark_detector import Detection  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402
from sk_tracking.ros.convert import to_holistic  # noqa: E402

CONFIGURED_MAX_MPS = 0.5  # tuning.test's max_linear_mps
HANDS = Layout(('right_hand', 'left_hand'))


def dynparam(*args):
    """Runs the dynparam tool (scripts/dynparam.py: Debian's dynparam) and returns its output."""
    out = subprocess.run([sys.executable, os.path.join(SCRIPTS, 'dynparam.py')] + list(args),
                         capture_output=True, text=True, timeout=DEADLINE_S)
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout


def descriptions(node):
    client = dynamic_reconfigure.client.Client(node, timeout=DEADLINE_S)
    return client, {d['name']: d for d in client.get_parameter_descriptions()}


class LiveTuning(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node('live_tuning_test')

    # --- robot control ------------------------------------------------------------------------

    def test_robot_control_speed_and_limits_change_live_never_past_the_configured_maximum(self):
        probe = TwistProbe(('cmd_vel',))
        sender = GestureSender(rate_hz=20.0)
        wait_for_connections(sender.pub)
        sender.start('GO', 'GO')
        try:
            def newest_linear():
                hit = probe.last('cmd_vel')
                return None if hit is None else hit[1].linear.x
            wait_for(newest_linear, lambda v: v is not None and math.isclose(v, 0.3, abs_tol=1e-9),
                     what='GO at the configured 0.3 m/s')

            # The dynparam tool: a lower speed, no restart.
            dynparam('set', '/robot_control', 'linear_speed_mps', '0.15')
            wait_for(newest_linear, lambda v: v is not None and math.isclose(v, 0.15, abs_tol=1e-9),
                     what='linear.x 0.15 after dynparam set linear_speed_mps 0.15')
            self.assertIn("'linear_speed_mps': 0.15", dynparam('get', '/robot_control'))

            # The bounds dynparam and rqt show are the configured ones.
            client, descr = descriptions('robot_control')
            self.assertEqual(descr['max_linear_mps']['max'], CONFIGURED_MAX_MPS)
            self.assertEqual(descr['linear_speed_mps']['max'], CONFIGURED_MAX_MPS)

            # More than the configured maximum: clamped to it.
            reply = client.update_configuration({'max_linear_mps': 3.0, 'linear_speed_mps': 3.0})
            self.assertEqual((reply['max_linear_mps'], reply['linear_speed_mps']), (0.5, 0.5))
            wait_for(newest_linear, lambda v: v is not None and math.isclose(v, 0.5, abs_tol=1e-9),
                     what='linear.x at the configured maximum 0.5')

            # A lower limit caps the speed in force.
            reply = client.update_configuration({'max_linear_mps': 0.2})
            self.assertEqual((reply['max_linear_mps'], reply['linear_speed_mps']), (0.2, 0.2))
            wait_for(newest_linear, lambda v: v is not None and math.isclose(v, 0.2, abs_tol=1e-9),
                     what='linear.x 0.2 after max_linear_mps 0.2')

            # NaN, which the server's own clamp lets through, is refused by robot control:
            # the values in force stay, so does the Twist.
            dynparam('set', '/robot_control', 'linear_speed_mps', 'nan')
            self.assertIn("'linear_speed_mps': 0.2", dynparam('get', '/robot_control'))
            reply = client.update_configuration({'max_angular_radps': float('nan')})
            self.assertEqual(reply['max_angular_radps'], 1.0)
            # Infinity is clamped by the server to the configured maximum, no further.
            reply = client.update_configuration({'max_linear_mps': float('inf')})
            self.assertEqual((reply['max_linear_mps'], reply['linear_speed_mps']), (0.5, 0.2))
            after_s = time.monotonic()
            hit = probe.wait_for(lambda t: True, 'cmd_vel', DEADLINE_S, after_s=after_s)
            self.assertIsNotNone(hit)
            self.assertAlmostEqual(hit[1].linear.x, 0.2)

            self.assertLessEqual(max(t.linear.x for _, t in probe.messages('cmd_vel')), CONFIGURED_MAX_MPS)
            client.update_configuration({'max_linear_mps': 0.5, 'linear_speed_mps': 0.3})  # back as configured
        finally:
            sender.stop()

    # --- detector -----------------------------------------------------------------------------

    def test_detector_threshold_changes_live(self):
        data_dir = tempfile.mkdtemp(prefix='sk_tracking_tuning_')
        log = open(os.path.join(data_dir, 'detector.log'), 'w')
        detector = None
        try:
            detector = start_detector(data_dir, log)
            # One frame, sent again and again: every gesture has the same probability.
            frame = pose_frame('GO')
            gestures = Collector('gesture', Gesture)
            streamer = Streamer('H_Topic', frame)
            try:
                seen = gestures.wait_for(lambda msgs: any(m.name == 'GO' for m in msgs), 'a GO gesture',
                                         timeout_s=90.0)
                probability = next(m.probability for m in seen if m.name == 'GO')
                self.assertLess(probability, 1.0)
                client, descr = descriptions('detector')
                self.assertEqual((descr['threshold']['min'], descr['threshold']['max']), (0.0, 1.0))

                above = (1.0 + probability) / 2
                self.assertAlmostEqual(client.update_configuration({'threshold': above})['threshold'], above)
                gestures.take()
                # Every gesture after the change is empty: wait for 20 in a row.
                gestures.wait_for(lambda msgs: len(msgs) >= 25 and all(m.name == '' for m in msgs[5:]),
                                  'empty gestures after threshold %.3f > p %.3f' % (above, probability))

                client.update_configuration({'threshold': probability / 2})
                gestures.take()
                gestures.wait_for(lambda msgs: any(m.name == 'GO' for m in msgs), 'GO again at a low threshold')

                reply = client.update_configuration({'threshold': float('nan')})
                self.assertAlmostEqual(reply['threshold'], probability / 2)
            finally:
                streamer.stop()
        finally:
            if detector is not None:
                detector.terminate()
                detector.wait(timeout=DEADLINE_S)
            log.close()
            shutil.rmtree(data_dir, ignore_errors=True)

    # --- hand follower ------------------------------------------------------------------------

    def test_hand_follower_gains_change_the_pan_tilt_command_live(self):
        hand = np.zeros((21, 4))
        hand[:, 0], hand[:, 1] = 0.8, 0.5  # right of the image centre: pan must turn right (decrease)

        def frame():
            return to_holistic(HANDS, Detection({'right_hand': hand, 'left_hand': None}, 640, 480, 0.0),
                               rospy.Time.now())
        commands = Collector('pan_tilt/command', JointState)
        streamer = Streamer('hands/H_Topic', frame)
        try:
            client, descr = descriptions('hand_follower')
            self.assertEqual(set(descr), {'pan_kp', 'pan_ki', 'pan_kd', 'tilt_kp', 'tilt_ki', 'tilt_kd'})
            self.assertEqual(descr['pan_kp']['max'], 20.0)
            # Gains 0: the command stays at home while the hand is off-centre.
            wait_for_connections(streamer.pub)
            msgs = commands.wait_for(lambda m: len(m) >= 30, '30 pan-tilt commands')
            self.assertTrue(all(m.position[0] == 0.0 for m in msgs), [m.position[0] for m in msgs[-5:]])

            dynparam('set', '/hand_follower', 'pan_kp', '0.1')
            commands.take()
            commands.wait_for(lambda m: m and m[-1].position[0] < -0.005, 'pan turning right after pan_kp 0.1')

            client.update_configuration({'pan_kp': 0.0})
            commands.take()
            # Still again: 20 equal commands in a row.
            commands.wait_for(lambda m: len(m) >= 25 and len({c.position[0] for c in m[5:]}) == 1,
                              'the pan holding still after pan_kp 0')
            reply = client.update_configuration({'pan_kp': float('nan'), 'tilt_kp': 1.0})
            self.assertEqual((reply['pan_kp'], reply['tilt_kp']), (0.0, 0.0))  # refused as a whole
        finally:
            streamer.stop()


if __name__ == '__main__':
    rostest.rosrun('sk_tracking', 'live_tuning', LiveTuning)
