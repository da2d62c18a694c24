#!/usr/bin/env python3
"""rostest node: the operator publisher in the chain publisher -> detector -> robot control.

Camera images of two people go to ``camera/image_raw``. The detector's bundle is the
fault tests' GO/STOP model with every class mapped to GO, so *any* person's pose on
``H_Topic`` would drive the robot: only the operator publisher keeps it still.

- ``test_bystanders_never_move_the_robot`` (registry media, runs on a fresh clone): two
  people, neither claims; zero Twist throughout, every H_Topic message "nobody".
- ``test_claim_drives_and_leaving_stops`` (../shared/media): a person with arms out
  (a drive gesture) next to one with arms down: zero Twist throughout; then the second
  raises both arms for the claim duration: the robot drives; then the operator leaves:
  control is released and the robot stops within ``lost_timeout_s`` plus a margin. The
  operator, and only the operator, is shown in RViz: skeleton markers in namespace
  ``body_<operator id>`` and TF ``camera -> body_<operator id>`` while in control, the
  markers deleted on the release; bystanders get neither.

Private parameter ``mode``: ``chain`` (default) or ``bad_param``.
"""

import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import cv2
import numpy as np
import rospy
import rostest
from cv_bridge import CvBridge
from sensor_msgs.msg import Image
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from cmd_vel_probe import TwistProbe, is_zero  # noqa: E402
from faults_replay_node import SCRIPTS, Node, RosoutWatcher, detector_args, train_bundle, wait_until  # noqa: E402
from media import REGISTRY_MEDIA, SHARED_MEDIA  # noqa: E402

from sk_tracking.msg import Gesture, Holistic, TrackedPeople  # noqa: E402

ACTIONS = 'mapping:\n  GO: {action: GO, min_probability: 0.0}\n  STOP: {action: GO, min_probability: 0.0}\n'
CLAIM_S = 1.0
LOST_S = 2.0
MARGIN_S = 3.0
FRAME_HZ = 10.0


def load(path, height=480):
    image = cv2.imread(path)
    scale = height / image.shape[0]
    return cv2.resize(image, (int(round(image.shape[1] * scale)), height))


class Camera:
    """Publishes one image (replaceable) on camera/image_raw at FRAME_HZ from a thread."""

    def __init__(self):
        self.pub = rospy.Publisher('camera/image_raw', Image, queue_size=1)
        self.bridge = CvBridge()
        self.image = None
        self.lock = threading.Lock()
        self.running = True
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def show(self, image):
        msg = self.bridge.cv2_to_imgmsg(np.ascontiguousarray(image), 'bgr8')
        with self.lock:
            self.image = msg

    def _loop(self):
        while self.running and not rospy.is_shutdown():
            with self.lock:
                msg = self.image
            if msg is not None:
                msg.header.stamp = rospy.Time.now()
                self.pub.publish(msg)
            time.sleep(1.0 / FRAME_HZ)

    def close(self):
        self.running = False
        self.thread.join(2.0)


class OperatorChainTest(unittest.TestCase):

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix='sk_operator_chain_')
        train_bundle(self.dir)
        actions = os.path.join(self.dir, 'any.yaml')
        with open(actions, 'w') as f:
            f.write(ACTIONS)
        self.nodes = [
            Node('operator_publisher.py', 'mediapipe', [
                '_source:=topic:camera/image_raw', '_solution:=pose', '_claim_duration_s:=%g' % CLAIM_S,
                '_lost_timeout_s:=%g' % LOST_S, '_max_people:=3'], self.dir),
            Node('detector.py', 'detector', detector_args(self.dir, actions), self.dir),
            Node('robot_control.py', 'robot_control', ['_timeout_s:=1.0', '_max_linear_accel_mps2:=5.0'], self.dir),
        ]
        self.watcher = RosoutWatcher()
        self.cmd = TwistProbe(('cmd_vel',))
        self.lock = threading.Lock()
        self.holistic, self.people, self.operator, self.gestures = [], [], [], []
        self.skeleton, self.tf = [], []
        rospy.Subscriber('skeleton', MarkerArray, self._keep, callback_args=self.skeleton)
        rospy.Subscriber('/tf', TFMessage, self._keep, callback_args=self.tf)
        rospy.Subscriber('gesture', Gesture, self._keep, callback_args=self.gestures)
        rospy.Subscriber('H_Topic', Holistic, self._keep, callback_args=self.holistic)
        rospy.Subscriber('tracked_people', TrackedPeople, self._keep, callback_args=self.people)
        rospy.Subscriber('operator', String, self._keep, callback_args=self.operator)
        self.camera = Camera()
        for node in self.nodes:
            node.start()
        # Every node up before anything is judged: a dead robot control would also be "still".
        connected = wait_until(lambda: self.cmd.subscribers[0].get_num_connections() > 0
                               and self.camera.pub.get_num_connections() > 0, 60.0, 0.1)
        self.assertTrue(connected and all(n.alive() for n in self.nodes), 'nodes did not come up:\n%s' % self.logs())

    def _keep(self, msg, store):
        with self.lock:
            store.append((time.monotonic(), msg))

    def tearDown(self):
        self.camera.close()
        for node in self.nodes:
            node.stop()
        shutil.rmtree(self.dir, ignore_errors=True)

    def logs(self):
        return '\n'.join(n.output()[-1500:] for n in self.nodes)

    def frames_with_people(self, n, after_s):
        def enough():
            with self.lock:
                got = [m for t, m in self.people if t > after_s and sum(p.visible for p in m.people) >= n]
            return got if len(got) >= 30 else None
        return wait_until(enough, 90.0, 0.1)

    def assert_still(self, after_s, what):
        moved = [m for t, m in self.cmd.messages('cmd_vel') if t >= after_s and not is_zero(m)]
        self.assertFalse(moved, 'the robot moved (%s): %s\n%s' % (what, moved[:1], self.logs()))
        with self.lock:
            leaked = [m for t, m in self.holistic if t >= after_s and (any(m.present) or m.operator_id)]
        self.assertFalse(leaked, 'landmarks reached H_Topic with nobody in control (%s)' % what)
        with self.lock:
            shown = [m.ns for t, a in self.skeleton if t >= after_s for m in a.markers if m.action == Marker.ADD]
            frames = [x.child_frame_id for t, m in self.tf if t >= after_s for x in m.transforms
                      if x.child_frame_id.startswith('body_')]
        self.assertFalse(shown or frames, 'a skeleton or a body frame with nobody in control (%s): %s'
                         % (what, sorted(set(shown + frames))))

    def markers_of(self, ns, action, after_s):
        with self.lock:
            return [m for t, a in self.skeleton if t >= after_s for m in a.markers
                    if m.ns == ns and m.action == action]

    def test_bystanders_never_move_the_robot(self):
        astronaut = load(os.path.join(REGISTRY_MEDIA, 'astronaut.png'), 400)
        self.camera.show(np.hstack([astronaut, cv2.flip(astronaut, 1)]))
        t0 = time.monotonic()
        people = self.frames_with_people(2, t0)
        self.assertTrue(people, 'the publisher never tracked both people:\n%s' % self.logs())
        self.assertTrue(all(not p.is_operator for m in people for p in m.people))
        # The chain is alive: the detector keeps answering, with no gesture.
        self.assertTrue(wait_until(lambda: len([g for t, g in list(self.gestures) if t > t0]) >= 10, 30.0),
                        'the detector sent nothing:\n%s' % self.logs())
        self.assertFalse([g for t, g in list(self.gestures) if t > t0 and g.action], 'a gesture with an action')
        self.assert_still(t0, 'two bystanders')
        self.assertTrue(all(n.alive() for n in self.nodes), self.logs())

    def test_claim_drives_and_leaving_stops(self):
        body = os.path.join(SHARED_MEDIA, 'body')
        if not os.path.isdir(SHARED_MEDIA):
            self.skipTest('../shared/media is absent (a fresh clone): no photos of a claim gesture')
        out = load(os.path.join(body, 'arms_out_full_body__tfjs.jpg'))
        down, up = load(os.path.join(body, 'arms_down__tfjs_pose1_f10.jpg')), load(os.path.join(body, 'arms_up__tfjs_pose1_f60.jpg'))
        # The bystander (left) holds a drive gesture, arms out, without ever claiming.
        self.camera.show(np.hstack([out, down]))
        t0 = time.monotonic()
        self.assertTrue(self.frames_with_people(2, t0), 'the publisher never tracked both people:\n%s' % self.logs())
        self.assert_still(t0, 'a bystander making a drive gesture')
        # The right-hand person claims: both arms up.
        self.camera.show(np.hstack([out, up]))
        t_claim = time.monotonic()
        drove = self.cmd.wait_for(lambda m: m.linear.x > 0, 'cmd_vel', 60.0, t_claim)
        self.assertIsNotNone(drove, 'the robot never drove after the claim:\n%s' % self.logs())
        self.assertGreaterEqual(drove[0] - t_claim, CLAIM_S, 'drove before the claim gesture was held long enough')
        self.assertTrue(wait_until(lambda: self.watcher.matching('mediapipe', 'claimed control'), 5.0))
        with self.lock:
            claimed = [m for _, m in self.operator if m.data]
        self.assertTrue(claimed, 'no operator on the operator topic')
        with self.lock:
            carried = [m for t, m in self.holistic if t > t_claim and any(m.present)]
        self.assertTrue(carried and all(m.operator_id == claimed[-1].data for m in carried),
                        'H_Topic does not carry the operator id with their landmarks')
        # In RViz: the operator's skeleton and body frame, under the image's frame.
        ns = 'body_' + claimed[-1].data
        self.assertTrue(wait_until(lambda: self.markers_of(ns, Marker.ADD, t_claim), 10.0),
                        'no skeleton markers in namespace %s' % ns)
        with self.lock:
            frames = [x for _, m in self.tf for x in m.transforms if x.child_frame_id == ns]
        self.assertTrue(frames and all(x.header.frame_id == 'camera' for x in frames), 'no TF camera -> %s' % ns)
        # The operator leaves; the bystander stays with arms out.
        self.camera.show(np.hstack([out, np.full_like(up, 90)]))
        t_gone = time.monotonic()
        stopped = self.cmd.wait_for(is_zero, 'cmd_vel', LOST_S + MARGIN_S + 10.0, t_gone)
        self.assertIsNotNone(stopped, 'the robot did not stop after the operator left')
        self.assertTrue(wait_until(lambda: self.watcher.matching('mediapipe', 'released control (out of view)'),
                                   LOST_S + MARGIN_S + 10.0), 'no release logged:\n%s' % self.logs())
        self.assertTrue(wait_until(lambda: self.markers_of(ns, Marker.DELETE, t_gone), 10.0),
                        'the skeleton of %s was not deleted when they left' % ns)
        print('claim -> drive %.2f s; operator gone -> zero Twist %.2f s'
              % (drove[0] - t_claim, stopped[0] - t_gone))
        # From the release on, the bystander's arms-out never moves the robot again.
        t_released = time.monotonic() + 0.5
        time.sleep(0.5)
        self.assertTrue(self.frames_with_people(1, t_released))
        self.assert_still(t_released, 'after the release, the bystander in view')


class OperatorBadParamTest(unittest.TestCase):

    def run_publisher(self, name, *params):
        # Each case its own node name: private parameters set with _x:= stay on the master.
        proc = subprocess.run([sys.executable, os.path.join(SCRIPTS, 'operator_publisher.py'),
                               '__name:=' + name] + list(params) + ['_source:=topic:camera/image_raw'],
                              capture_output=True, text=True, timeout=60)
        return proc.returncode, proc.stdout + proc.stderr

    def test_bad_parameters_exit_2_naming_them(self):
        for param, name in (('_max_people:=0', 'max_people'), ('_max_people:=-3', 'max_people'),
                            ('_claim_duration_s:=nan', 'claim_duration_s'),
                            ('_max_body_topics:=0', 'max_body_topics'),
                            ('_body_topics_timeout_s:=-1', 'body_topics_timeout_s'),
                            ('_bodies_ns:=bad ns!', 'bodies_ns')):
            code, output = self.run_publisher('operator_bad_' + name, param)
            self.assertEqual(code, 2, '%s: exit %s\n%s' % (param, code, output))
            self.assertIn(name, output)
            self.assertNotIn('Traceback', output)


if __name__ == '__main__':
    rospy.init_node('operator_chain_test')
    if rospy.get_param('~mode', 'chain') == 'bad_param':
        rostest.rosrun('sk_tracking', 'operator_bad_param', OperatorBadParamTest)
    else:
        rostest.rosrun('sk_tracking', 'operator_chain', OperatorChainTest)
