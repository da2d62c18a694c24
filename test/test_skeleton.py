"""People placed as metric skeletons in the camera frame (sk_tracking.perception.skeleton)."""

import cv2
import numpy as np
import pytest

import media
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.perception.landmark_detector import Detection, LandmarkDetector
from sk_tracking.perception.landmarks import Hand, Pose
from sk_tracking.perception.skeleton import (OPTICAL_TO_BODY, SkeletonBuilder, SkeletonError, fit_translation,
                                             pinhole_camera, quaternion_xyzw, resolve_convention)
from sk_tracking.perception.skeleton_config import skeleton_config

BODY = ('right_hand', 'left_hand', 'pose')


def lookup_from(values):
    return lambda name: values.get(name, MISSING)


@pytest.fixture(scope='module')
def holistic():
    with LandmarkDetector('holistic', BODY, static_image_mode=True) as detector:
        yield detector


@pytest.fixture(scope='module')
def astronaut(holistic):
    return holistic.process(cv2.imread(media.registry('astronaut.png')))


def project(points, camera):
    return points[:, :2] / points[:, 2:3] * [camera.fx, camera.fy] + [camera.cx, camera.cy]


def test_fit_translation_recovers_where_a_shape_stands():
    camera = pinhole_camera(640, 480, 60.0)
    rng = np.random.default_rng(3)
    shape = rng.uniform(-0.4, 0.4, (20, 3))
    t_true = np.array([0.3, -0.2, 2.5])
    pixels = project(shape + t_true, camera)
    np.testing.assert_allclose(fit_translation(shape, pixels, np.ones(20), camera), t_true, atol=1e-9)
    # Weight 0 removes a joint from the fit: a wild pixel there changes nothing.
    pixels[0] += 300
    weights = np.ones(20)
    weights[0] = 0
    np.testing.assert_allclose(fit_translation(shape, pixels, weights, camera), t_true, atol=1e-9)


def test_fit_translation_refuses_what_is_not_in_front_of_the_camera():
    camera = pinhole_camera(640, 480, 60.0)
    shape = np.array([[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.0, 0.5, 0.1]])
    behind = np.array([0.0, 0.0, -2.0])
    assert fit_translation(shape, project(shape + behind, camera), np.ones(3), camera) is None
    assert fit_translation(shape[:1], project(shape[:1] + [0, 0, 2.0], camera), np.ones(1), camera) is None


def test_a_photographed_person_is_placed_where_their_pixels_are(astronaut):
    skeleton = SkeletonBuilder(60.0, 'optical').build(astronaut)
    camera = pinhole_camera(astronaut.width, astronaut.height, 60.0)
    pose_px = astronaut.landmarks['pose'][:, :2] * [astronaut.width, astronaut.height]
    shown = skeleton.visible['pose']
    assert shown.sum() >= 10
    error_px = np.linalg.norm(project(skeleton.points['pose'], camera) - pose_px, axis=1)[shown]
    assert error_px.mean() < 0.05 * astronaut.width, error_px.mean()
    # The fit agrees with the two-joint estimate: depth = f * shoulder span (m) / span (px).
    world = astronaut.world_landmarks['pose']
    span_px = np.linalg.norm(pose_px[Pose.LEFT_SHOULDER] - pose_px[Pose.RIGHT_SHOULDER])
    span_m = np.linalg.norm(world[Pose.LEFT_SHOULDER, :2] - world[Pose.RIGHT_SHOULDER, :2])
    shoulders_depth = camera.fx * span_m / span_px - world[[Pose.LEFT_SHOULDER, Pose.RIGHT_SHOULDER], 2].mean()
    assert skeleton.depth_m == pytest.approx(shoulders_depth, rel=0.25)
    assert 0.4 < skeleton.depth_m < 3.0  # an upper-body portrait
    # A wider lens makes the same picture nearer.
    assert SkeletonBuilder(90.0, 'optical').build(astronaut).depth_m < 0.7 * skeleton.depth_m


def test_in_the_body_convention_a_person_stands_upright_in_front(astronaut):
    skeleton = SkeletonBuilder(60.0, 'body').build(astronaut)
    pose = skeleton.points['pose']
    assert (pose[:, 0] > 0.2).all()                            # x forward: in front of the camera
    assert pose[Pose.NOSE, 2] > pose[Pose.LEFT_SHOULDER, 2] > skeleton.root[2]     # z up
    # The person's left shoulder is on the camera's right (-y) when they face it.
    assert pose[Pose.LEFT_SHOULDER, 1] < pose[Pose.RIGHT_SHOULDER, 1]
    upper_arm = np.linalg.norm(pose[Pose.LEFT_SHOULDER] - pose[Pose.LEFT_ELBOW])
    assert 0.15 < upper_arm < 0.4
    # body_<id>: x faces the camera (back along the camera's x), z up, a proper rotation.
    r = skeleton.rotation
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-9)
    assert np.linalg.det(r) == pytest.approx(1.0)
    assert r[0, 0] < -0.8
    assert r[2, 2] > 0.8


def test_optical_and_body_conventions_are_one_rotation_apart(astronaut):
    optical = SkeletonBuilder(60.0, 'optical').build(astronaut)
    body = SkeletonBuilder(60.0, 'body').build(astronaut)
    np.testing.assert_allclose(body.points['pose'], optical.points['pose'] @ OPTICAL_TO_BODY.T)
    np.testing.assert_allclose(body.rotation, OPTICAL_TO_BODY @ optical.rotation)
    assert optical.points['pose'][Pose.NOSE, 1] < optical.root[1]   # optical y is down


def test_holistic_hands_hang_from_the_pose_wrists(holistic):
    detection = holistic.process(cv2.imread(media.shared('body/arms_out_full_body__tfjs.jpg')))
    skeleton = SkeletonBuilder(60.0, 'body').build(detection)
    for side, wrist in (('right_hand', Pose.RIGHT_WRIST), ('left_hand', Pose.LEFT_WRIST)):
        hand = skeleton.points[side]
        np.testing.assert_allclose(hand[Hand.WRIST], skeleton.points['pose'][wrist])
        span_m = np.linalg.norm(hand[Hand.WRIST] - hand[Hand.MIDDLE_FINGER_TIP])
        assert 0.08 < span_m < 0.3, (side, span_m)
    # Arms out sideways: the hands are further out than the elbows.
    assert skeleton.points['left_hand'][Hand.MIDDLE_FINGER_TIP, 1] < skeleton.points['pose'][Pose.LEFT_ELBOW, 1]


def test_hands_solution_places_each_hand_by_itself():
    with LandmarkDetector('hands', ('right_hand', 'left_hand'), static_image_mode=True) as detector:
        detection = detector.process(cv2.imread(media.shared('hands/open_palm_two_hands__tfjs.jpg')))
    skeleton = SkeletonBuilder(60.0, 'optical').build(detection)
    camera = pinhole_camera(detection.width, detection.height, 60.0)
    assert skeleton.root is None and skeleton.rotation is None  # no body, no body frame
    for side in ('right_hand', 'left_hand'):
        px = detection.landmarks[side][:, :2] * [detection.width, detection.height]
        assert np.linalg.norm(project(skeleton.points[side], camera) - px, axis=1).mean() < 0.05 * detection.width
        assert 0.05 < skeleton.points[side][Hand.WRIST, 2] < 1.0  # a close-up


def test_a_mirrored_view_gives_the_same_person(holistic):
    image = cv2.imread(media.registry('astronaut.png'))
    plain = SkeletonBuilder(60.0, 'body').build(holistic.process(image))
    with LandmarkDetector('holistic', BODY, static_image_mode=True, mirrored=True) as mirrored_detector:
        flipped = mirrored_detector.process(cv2.flip(image, 1))
    unmirrored = SkeletonBuilder(60.0, 'body', mirrored=True).build(flipped)
    for joint in (Pose.LEFT_SHOULDER, Pose.RIGHT_SHOULDER, Pose.NOSE, Pose.LEFT_ELBOW):
        np.testing.assert_allclose(unmirrored.points['pose'][joint], plain.points['pose'][joint], atol=0.08)
    # Without un-mirroring the person would have their left shoulder on the wrong side.
    wrong = SkeletonBuilder(60.0, 'body').build(flipped)
    assert wrong.points['pose'][Pose.LEFT_SHOULDER, 1] > wrong.points['pose'][Pose.RIGHT_SHOULDER, 1]


def test_nobody_and_pose_without_world_landmarks_place_nobody():
    builder = SkeletonBuilder()
    assert builder.build(Detection({'pose': None}, 640, 480, 0.0, {})) is None
    pose = np.zeros((33, 4))
    pose[:, :2], pose[:, 3] = 0.5, 1.0
    assert builder.build(Detection({'pose': pose}, 640, 480, 0.0)) is None


def test_quaternion_rotates_like_its_matrix():
    rng = np.random.default_rng(7)
    for _ in range(50):
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        r = q * np.sign(np.linalg.det(q))
        x, y, z, w = quaternion_xyzw(r)
        expected = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                             [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                             [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
        np.testing.assert_allclose(expected, r, atol=1e-9)


def test_auto_convention_reads_the_frame_name():
    assert resolve_convention('auto', 'camera') == 'body'
    assert resolve_convention('auto', 'head_camera_rgb_optical_frame') == 'optical'
    assert resolve_convention('auto', 'camera_optical') == 'optical'
    assert resolve_convention('body', 'x_optical_frame') == 'body'
    with pytest.raises(SkeletonError, match='camera_convention'):
        resolve_convention('sideways', 'camera')
    with pytest.raises(SkeletonError, match='convention'):
        SkeletonBuilder(60.0, 'auto')


def test_skeleton_config_defaults():
    cfg = skeleton_config(lookup_from({}))
    assert (cfg.publish_markers, cfg.marker_topic, cfg.publish_tf, cfg.body_id) == (True, 'skeleton', True, 'b1')
    assert (cfg.horizontal_fov_deg, cfg.camera_convention, cfg.marker_lifetime_s) == (60.0, 'auto', 1.0)


@pytest.mark.parametrize('name, value', [
    ('marker_topic', ''), ('marker_topic', 3), ('body_id', 'b 1'), ('body_id', 'a/b'), ('body_id', ''),
    ('horizontal_fov_deg', 0), ('horizontal_fov_deg', 180), ('horizontal_fov_deg', 'wide'),
    ('camera_convention', 'upside_down'), ('marker_lifetime_s', -1), ('publish_markers', 'maybe'),
    ('publish_tf', 2)])
def test_skeleton_config_names_the_bad_parameter(name, value):
    with pytest.raises(ParameterError, match=name):
        skeleton_config(lookup_from({name: value}))


def test_a_calibrated_distorted_camera_places_a_shape_where_it_stands():
    from sk_tracking.perception.camera_model import CameraModel
    camera = CameraModel(1280, 720, 900.0, 960.0, 610.0, 380.0, 'plumb_bob', (-0.3, 0.1, 0.001, -0.001, 0.0))
    rng = np.random.default_rng(5)
    shape = rng.uniform(-0.5, 0.5, (33, 3)) * [1.0, 2.0, 0.3]        # a person-sized cloud of joints
    t_true = np.array([1.2, 0.3, 3.0])                                # off-centre, where the lens bends
    pixels, _ = cv2.projectPoints(shape + t_true, np.zeros(3), np.zeros(3), np.array(camera.k).reshape(3, 3),
                                  np.array(camera.distortion))
    pose = np.ones((33, 4))
    pose[:, :2] = pixels.reshape(-1, 2) / [camera.width, camera.height]
    detection = Detection({'pose': pose}, camera.width, camera.height, 0.0, {'pose': np.column_stack([shape, pose[:, 3]])})
    skeleton = SkeletonBuilder(60.0, 'optical').build(detection, camera)
    np.testing.assert_allclose(skeleton.root, t_true, atol=2e-3)
    np.testing.assert_allclose(skeleton.points['pose'], shape + t_true, atol=2e-3)
