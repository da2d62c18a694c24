#!/usr/bin/env python3
"""rostest node for the detector: trains a bundle on real landmarks, starts ``detector.py``
with it, plays a recorded sequence of Holistic frames and checks the Gesture names.

The training rows are MediaPipe's landmarks of the labelled body photos (and arms-down
video frames), augmented; the played sequence is MediaPipe's landmarks of the same photos
with the person shrunk and moved, so the model sees frames it was not trained on.

Private parameter ``mode``: ``sequence`` (names, smoothing, missing parts, actions,
malformed and mismatched messages, overlay) or ``bad_param`` (exit code 2 with the
parameter named; a broken bundle the same way, in one line, never a traceback).
"""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import cv2
import numpy as np
import rospkg
import rospy
import rostest
from cv_bridge import CvBridge
from sensor_msgs.msg import Image

# The real folder, not the catkin workspace link, so media.py finds ../shared/media.
HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
import body_samples  # noqa: E402  (test helper beside this file)
from media import SHARED_MEDIA, REGISTRY_MEDIA  # noqa: E402
from ros_helpers import messages_taken, wait_for  # noqa: E402

from sk_tracking.data.dataset import Dataset  # noqa: E402
from sk_tracking.learning.bundle import Bundle  # noqa: E402
from sk_tracking.learning.models_folder import models_dir  # noqa: E402
from sk_tracking.learning.training import train
from sk_tracking.msg import Gesture, Holistic  # noqa: E402
from sk_tracking.perception.landmarks import Pose  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402

LAYOUT = Layout(('right_hand', 'left_hand', 'pose'))
ACTIONS_YAML = ('mapping:\n  arms_up: {action: GO, min_probability: 0.5}\n'
                '  arms_out: {action: STOP, min_probability: 0.5}\n')


def detector_script():
    return os.path.join(rospkg.RosPack().get_path('sk_tracking'), 'scripts', 'detector.py')


def start_detector(*params, log=None):
    """Runs detector.py under this test's ROS master with private ``_name:=value`` params.

    Its output goes to ``log`` (an open file) when given, else to a pipe to read at exit.
    """
    return subprocess.Popen([sys.executable, detector_script(), '__name:=detector'] + list(params),
                            stdout=log or subprocess.PIPE, stderr=subprocess.STDOUT, text=True)


def holistic(stamp_index, pose_row=None, parts=LAYOUT.parts):
    layout = Layout(parts)
    landmarks = {p: None for p in layout.parts}
    if pose_row is not None:
        landmarks['pose'] = pose_row.reshape(33, 4)
    h_key, present = layout.pack(landmarks)
    msg = Holistic()
    msg.header.stamp = rospy.Time(1000 + stamp_index)
    msg.parts, msg.present, msg.H_Key = list(layout.parts), present, h_key.tolist()
    msg.width, msg.height = 640, 480
    return msg


class DetectorSequenceTest(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.data_dir = tempfile.mkdtemp(prefix='sk_tracking_detector_')
        cls.proc = None

    @classmethod
    def tearDownClass(cls):
        if cls.proc is not None and cls.proc.poll() is None:
            cls.proc.terminate()
            cls.proc.wait(10)
        shutil.rmtree(cls.data_dir, ignore_errors=True)

    def _train(self):
        if not os.path.isdir(SHARED_MEDIA):
            self.skipTest('../shared/media is absent: no labelled photos to train on')
        X, y, groups = body_samples.dataset_rows(SHARED_MEDIA, os.path.join(REGISTRY_MEDIA, 'sports2d_demo.mp4'),
                                                 20)
        result = train(Dataset(X, y, body_samples.LAYOUT, groups, {}, ''), algorithms='lr')
        Bundle.from_training(result).save(os.path.join(models_dir(self.data_dir), 'arms'))
        with open(os.path.join(self.data_dir, 'actions.yaml'), 'w') as f:
            f.write(ACTIONS_YAML)

    def _recorded_frames(self):
        """(label, pose row) per photo, the person moved and shrunk; arms_up, arms_out, arms_down."""
        frames = {}
        for label, path in body_samples.photo_paths(SHARED_MEDIA):
            if label not in frames:
                image = body_samples.moved_person(cv2.imread(path), 0.75, (0.2, 0.2))
                frames[label] = body_samples.pose_row(image)
        return frames

    def test_recorded_sequence_gives_the_expected_gesture_names(self):
        self._train()
        frames = self._recorded_frames()
        got = {}
        images = []
        rospy.Subscriber('gesture', Gesture, lambda m: got.__setitem__(m.header.stamp.secs - 1000, m))
        rospy.Subscriber('gesture_image', Image, images.append)
        pub = rospy.Publisher('H_Topic', Holistic, queue_size=20)
        image_pub = rospy.Publisher('camera_image', Image, queue_size=1)
        type(self).proc = start_detector('_model:=arms', '_data_dir:=' + self.data_dir, '_smoothing_frames:=2',
                                         '_threshold:=0.5', '_image_topic:=camera_image',
                                         '_actions:=' + os.path.join(self.data_dir, 'actions.yaml'),
                                         log=open(os.path.join(self.data_dir, 'detector.log'), 'w'))
        gesture_sub = rospy.Subscriber('gesture', Gesture, lambda m: None)  # counts the connection only
        image_sub = rospy.Subscriber('gesture_image', Image, lambda m: None)

        def connected():
            if self.proc.poll() is not None:
                with open(os.path.join(self.data_dir, 'detector.log')) as f:
                    self.fail('detector ended: %s' % f.read())
            return [e.get_num_connections() for e in (pub, image_pub, gesture_sub, image_sub)]
        wait_for(connected, lambda got: min(got) > 0, timeout_s=60,
                 what='the detector connected (H_Topic, camera_image, gesture, gesture_image)')
        # (frame, expected name): smoothing 2 hides each pose's first frame; a frame
        # without a pose is "" and restarts the count. The detector keeps only the newest
        # frame, so each frame waits for its own gesture before the next one goes.
        plan = [('arms_up', ''), ('arms_up', 'arms_up'), ('arms_up', 'arms_up'), (None, ''),
                ('arms_out', ''), ('arms_out', 'arms_out'), ('arms_down', ''), ('arms_down', 'arms_down'),
                ('arms_down', 'arms_down')]
        for i, (label, _) in enumerate(plan):
            pub.publish(holistic(i, frames[label] if label else None))
            wait_for(lambda: sorted(got), lambda seen, i=i: i in seen, what='the gesture of frame %d' % i)
        # A message with the wrong number of values and one without the pose part: dropped.
        # Each is sent once the previous one has been taken in, so neither is displaced
        # unread; a frame after them is answered, so an answer to them would be in by then.
        bad = holistic(50, frames['arms_up'])
        bad.H_Key = bad.H_Key[:-4]
        for msg in (bad, holistic(51, None, parts=('right_hand',))):
            before = messages_taken('/detector', '/H_Topic')
            pub.publish(msg)
            wait_for(lambda: messages_taken('/detector', '/H_Topic'), lambda n, b=before: n > b,
                     what='the detector to take in frame %d' % (msg.header.stamp.secs - 1000))
        pub.publish(holistic(52, frames['arms_down']))  # the overlay below draws its landmarks
        wait_for(lambda: sorted(got), lambda seen: 52 in seen, what='the gesture of frame 52')
        # The overlay: an image arrives after an arms_down frame.
        bridge = CvBridge()
        canvas = np.zeros((480, 640, 3), np.uint8)
        image_pub.publish(bridge.cv2_to_imgmsg(canvas, 'bgr8'))
        wait_for(lambda: len(images), what='an overlay image on gesture_image')
        self.assertEqual([got[i].name for i in range(len(plan))],
                         [name for _, name in plan])
        self.assertNotIn(50, got)
        self.assertNotIn(51, got)
        self.assertIsNone(self.proc.poll(), 'the detector must survive malformed messages')
        self.assertEqual(got[1].action, 'GO')
        self.assertEqual(got[5].action, 'STOP')
        self.assertEqual(got[7].action, '')  # arms_down is not mapped
        self.assertEqual(got[0].probability, 0.0)
        self.assertGreater(got[1].probability, 0.5)
        self.assertEqual(got[1].source, 'arms')
        self.assertTrue(images, 'no overlay image on gesture_image')
        overlay = bridge.imgmsg_to_cv2(images[-1], 'bgr8')
        ear = frames['arms_down'].reshape(33, 4)[Pose.LEFT_EAR, :2] * (640, 480)
        ys, xs = np.nonzero(overlay.any(axis=2))
        self.assertTrue(len(xs), 'the overlay is blank')
        self.assertLess(abs(xs.min() - (ear[0] + 10)), 15)
        self.assertLess(abs(ys.min() - (ear[1] - 30)), 15)


class DetectorBadParamTest(unittest.TestCase):

    def run_detector(self, *params):
        proc = start_detector(*params)
        out, _ = proc.communicate(timeout=60)
        # _name:=value parameters stay on the parameter server; the next run starts clean.
        if rospy.has_param('/detector'):
            rospy.delete_param('/detector')
        return proc.returncode, out

    def test_bad_parameters_end_the_node_with_code_2_naming_them(self):
        data_dir = tempfile.mkdtemp(prefix='sk_tracking_detector_bad_')
        try:
            code, out = self.run_detector('_data_dir:=' + data_dir)
            self.assertEqual(code, 2, out)
            self.assertIn('parameter model is required', out)
            code, out = self.run_detector('_model:=nothing', '_data_dir:=' + data_dir)
            self.assertEqual(code, 2, out)
            self.assertIn('parameter model:', out)
            self.assertIn('no such bundle', out)
            code, out = self.run_detector('_model:=/etc/passwd', '_data_dir:=' + data_dir)
            self.assertEqual(code, 2, out)
            self.assertIn('outside the data directory', out)
            code, out = self.run_detector('_model:=x', '_data_dir:=' + data_dir, '_smoothing_frames:=0')
            self.assertEqual(code, 2, out)
            self.assertIn('parameter smoothing_frames', out)
            code, out = self.run_detector('_model:=x', '_data_dir:=' + data_dir, '_threshold:=1.5')
            self.assertEqual(code, 2, out)
            self.assertIn('parameter threshold must be <= 1', out)
        finally:
            shutil.rmtree(data_dir, ignore_errors=True)

    def test_a_bad_bundle_ends_the_node_with_code_2_and_one_line(self):
        data_dir = tempfile.mkdtemp(prefix='sk_tracking_detector_bundle_')
        try:
            for name, expected in write_bad_bundles(data_dir):
                code, out = self.run_detector('_model:=' + name, '_data_dir:=' + data_dir)
                self.assertEqual(code, 2, out)
                self.assertNotIn('Traceback', out)
                fatal = [line for line in out.splitlines() if 'bad parameter' in line]
                self.assertEqual(len(fatal), 1, out)
                self.assertIn('parameter model: ', fatal[0])
                self.assertIn(expected, fatal[0], name)
        finally:
            shutil.rmtree(data_dir, ignore_errors=True)


def write_bad_bundles(data_dir):
    """Broken bundles in ``data_dir``/models; returns (name, expected message part) pairs."""
    import hashlib
    import json
    import zipfile
    import synthetic  # noqa: E402  (test helper beside this file)
    good = Bundle.from_training(train(synthetic.dataset(), algorithms='lr')).save(
        os.path.join(models_dir(data_dir), 'good'))
    with zipfile.ZipFile(good) as z:
        members = {n: z.read(n) for n in z.namelist()}
    meta = json.loads(members['meta.json'])

    def write(name, consistent=True, **changed):
        contents = dict(members, **changed)
        if consistent:
            contents['SHA256SUMS'] = ''.join('%s  %s\n' % (hashlib.sha256(contents[n]).hexdigest(), n)
                                             for n in ('meta.json', 'model.skops')).encode()
        with zipfile.ZipFile(os.path.join(models_dir(data_dir), name + '.skbundle'), 'w',
                             zipfile.ZIP_DEFLATED) as z:
            for n, data in sorted(contents.items()):
                z.writestr(n, data)

    write('meta_list', **{'meta.json': b'[1, 2]'})
    write('parts_5', **{'meta.json': json.dumps(dict(meta, parts=5)).encode()})
    write('classes_null', **{'meta.json': json.dumps(dict(meta, classes=None)).encode()})
    write('edited', consistent=False, **{'meta.json': json.dumps(dict(meta, parts=['right_hand'])).encode()})
    write('huge_meta', **{'meta.json': b' ' * (2 << 20)})
    with open(good, 'rb') as f:
        data = f.read()
    with open(os.path.join(models_dir(data_dir), 'truncated.skbundle'), 'wb') as f:
        f.write(data[:len(data) // 2])
    return [('meta_list', 'meta.json must be a JSON object, got list'),
            ('parts_5', 'parts must be a list of non-empty strings, got 5'),
            ('classes_null', 'classes must be a list of non-empty strings, got None'),
            ('edited', 'meta.json checksum'),
            ('huge_meta', 'more than the 1048576 a bundle member may hold'),
            ('truncated', 'not a model bundle')]


if __name__ == '__main__':
    rospy.init_node('detector_test')
    mode = rospy.get_param('~mode', 'sequence')
    case = {'sequence': DetectorSequenceTest, 'bad_param': DetectorBadParamTest}[mode]
    rostest.rosrun('sk_tracking', 'detector_' + mode, case)
