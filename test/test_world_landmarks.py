"""Detection carries MediaPipe's world landmarks (metres) where the solution gives them."""

import cv2
import numpy as np
import pytest

import media
from sk_tracking.perception.landmark_detector import Detection, LandmarkDetector
from sk_tracking.perception.landmarks import Hand, Pose


@pytest.fixture(scope='module')
def astronaut():
    return cv2.imread(media.registry('astronaut.png'))


@pytest.mark.parametrize('solution, parts', [('holistic', ('right_hand', 'left_hand', 'pose')),
                                             ('pose', ('pose',))])
def test_pose_world_landmarks_are_metres_about_the_hips(astronaut, solution, parts):
    with LandmarkDetector(solution, parts, static_image_mode=True) as detector:
        detection = detector.process(astronaut)
    world = detection.world_landmarks['pose']
    image = detection.landmarks['pose']
    assert world.shape == (33, 4)
    shoulders_m = np.linalg.norm(world[Pose.LEFT_SHOULDER, :3] - world[Pose.RIGHT_SHOULDER, :3])
    assert 0.25 <= shoulders_m <= 0.5, shoulders_m
    # Origin midway between the hips; the shoulders above them (y down, as the image's).
    hips = (world[Pose.LEFT_HIP, :3] + world[Pose.RIGHT_HIP, :3]) / 2
    assert np.linalg.norm(hips) < 0.02
    assert world[Pose.LEFT_SHOULDER, 1] < -0.3 and world[Pose.RIGHT_SHOULDER, 1] < -0.3
    # A 3-D body: depth varies by centimetres to decimetres; not the normalised image values.
    assert 0.05 < np.ptp(world[:, 2]) < 1.0
    assert np.abs(world[:, :2] - image[:, :2]).max() > 0.3
    # Visibility is the image landmarks' own.
    np.testing.assert_allclose(world[:, 3], image[:, 3])
    # Holistic gives no world landmarks for hands: the dict says so by leaving them out.
    assert set(detection.world_landmarks) == {'pose'}


def test_nobody_has_no_world_landmarks():
    with LandmarkDetector('pose', ('pose',), static_image_mode=True) as detector:
        detection = detector.process(np.full((240, 320, 3), 255, np.uint8))
    assert detection.landmarks['pose'] is None
    assert detection.world_landmarks == {}


def test_hands_solution_gives_each_hand_its_own_world_landmarks():
    image = cv2.imread(media.shared('hands/open_palm_two_hands__tfjs.jpg'))
    with LandmarkDetector('hands', ('right_hand', 'left_hand'), static_image_mode=True) as detector:
        detection = detector.process(image)
    for side in ('right_hand', 'left_hand'):
        world = detection.world_landmarks[side]
        span_m = np.linalg.norm(world[Hand.WRIST, :3] - world[Hand.MIDDLE_FINGER_TIP, :3])
        assert 0.1 <= span_m <= 0.25, (side, span_m)
        assert np.linalg.norm(world[:, :3].mean(axis=0)) < 0.05  # origin near the hand's centre
        # The world hand goes with its own image hand: fingertips upwards in both or in neither.
        image_up = detection.landmarks[side][Hand.MIDDLE_FINGER_TIP, 1] < detection.landmarks[side][Hand.WRIST, 1]
        assert image_up == (world[Hand.MIDDLE_FINGER_TIP, 1] < world[Hand.WRIST, 1])
    # The photo's two hands point opposite ways: a swap of the world hands would show here.
    assert (detection.world_landmarks['right_hand'][Hand.MIDDLE_FINGER_TIP, 1]
            * detection.world_landmarks['left_hand'][Hand.MIDDLE_FINGER_TIP, 1]) < 0


def test_mirrored_world_pose_swaps_sides_like_the_image_pose(astronaut):
    with LandmarkDetector('pose', ('pose',), static_image_mode=True) as plain, \
            LandmarkDetector('pose', ('pose',), static_image_mode=True, mirrored=True) as mirrored:
        a, b = plain.process(astronaut), mirrored.process(astronaut)
    np.testing.assert_allclose(b.world_landmarks['pose'][Pose.LEFT_SHOULDER],
                               a.world_landmarks['pose'][Pose.RIGHT_SHOULDER])


def test_older_callers_build_a_detection_without_world_landmarks():
    assert Detection({}, 640, 480, 0.0).world_landmarks is None
