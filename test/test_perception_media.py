"""MediaPipe on real pixels: hands, bodies, nothing, and the handedness convention."""

import cv2
import media
import numpy as np
import pytest

from sk_tracking.perception.landmark_detector import LandmarkDetector, PerceptionError, assign_hand_sides, hands_side
from sk_tracking.perception.landmarks import Hand, Pose

BODY_PARTS = ('right_hand', 'left_hand', 'pose')


@pytest.fixture(scope='module')
def hands_detector():
    with LandmarkDetector('hands', ('right_hand', 'left_hand'), static_image_mode=True) as det:
        yield det


@pytest.fixture(scope='module')
def holistic_detector():
    with LandmarkDetector('holistic', BODY_PARTS, static_image_mode=True) as det:
        yield det


@pytest.fixture(scope='module')
def pose_detector():
    with LandmarkDetector('pose', ('pose',), static_image_mode=True) as det:
        yield det


def found(detection):
    return {part: values is not None for part, values in detection.landmarks.items()}


@pytest.mark.parametrize('rel', ['hands/fist__tfjs_asl_f250.jpg', 'hands/index_up__tfjs_asl_f150.jpg'])
def test_hands_solution_finds_the_hand_in_a_close_up(hands_detector, rel):
    detection = hands_detector.process(cv2.imread(media.shared(rel)))
    assert sum(found(detection).values()) == 1
    hand = next(v for v in detection.landmarks.values() if v is not None)
    assert hand.shape == (21, 4)
    assert ((hand[:, :2] >= -0.05) & (hand[:, :2] <= 1.05)).all()


def test_two_open_hands_get_one_side_each(hands_detector):
    detection = hands_detector.process(cv2.imread(media.shared('hands/open_palm_two_hands__tfjs.jpg')))
    assert found(detection) == {'right_hand': True, 'left_hand': True}
    # Facing an unmirrored camera, the person's right hand is the one on the image's left.
    assert detection.landmarks['right_hand'][Hand.WRIST, 0] < detection.landmarks['left_hand'][Hand.WRIST, 0]


def test_holistic_finds_nothing_in_a_hand_close_up(holistic_detector):
    detection = holistic_detector.process(cv2.imread(media.shared('hands/fist__tfjs_asl_f250.jpg')))
    assert not any(found(detection).values())


@pytest.mark.parametrize('rel', ['body/arms_down__tfjs_pose1_f10.jpg', 'body/arms_up__tfjs_pose1_f60.jpg',
                                 'body/arms_out__sports2d_f15.jpg', 'body/arms_up__sports2d_f54.jpg'])
def test_pose_is_found_on_full_body_photos(pose_detector, rel):
    detection = pose_detector.process(cv2.imread(media.shared(rel)))
    pose = detection.landmarks['pose']
    assert pose is not None
    assert (pose[:, 3] > 0.5).sum() >= 25


def test_pose_on_registry_photo_astronaut(pose_detector):
    detection = pose_detector.process(cv2.imread(media.registry('astronaut.png')))
    pose = detection.landmarks['pose']
    assert pose is not None
    assert pose[Pose.NOSE, 3] > 0.9
    # The upper body is in view; the ankles are not.
    assert pose[Pose.LEFT_ANKLE, 3] < 0.5


@pytest.mark.slow
def test_holistic_on_registry_video_finds_people_and_hands():
    with LandmarkDetector('holistic', BODY_PARTS) as detector:
        cap = cv2.VideoCapture(media.registry('sports2d_demo.mp4'))
        counts = {part: 0 for part in BODY_PARTS}
        n = 0
        while n < 60:
            ok, frame = cap.read()
            if not ok:
                break
            n += 1
            for part, ok_part in found(detector.process(frame)).items():
                counts[part] += ok_part
    assert n == 60
    assert counts['pose'] >= 55
    assert counts['right_hand'] + counts['left_hand'] >= 20


def test_nothing_is_found_in_a_blank_frame(holistic_detector, hands_detector, pose_detector):
    blank = np.full((480, 640, 3), 255, np.uint8)
    for detector in (holistic_detector, hands_detector, pose_detector):
        detection = detector.process(blank)
        assert not any(found(detection).values())
        assert (detection.width, detection.height) == (640, 480)


def test_holistic_hands_and_pose_name_the_persons_own_sides(holistic_detector):
    detection = holistic_detector.process(cv2.imread(media.shared('body/arms_out_full_body__tfjs.jpg')))
    pose = detection.landmarks['pose']
    # The person faces the camera: their left wrist appears on the image's right.
    assert pose[Pose.LEFT_WRIST, 0] > pose[Pose.NOSE, 0] > pose[Pose.RIGHT_WRIST, 0]
    left, right = detection.landmarks['left_hand'], detection.landmarks['right_hand']
    assert np.hypot(*(left[Hand.WRIST, :2] - pose[Pose.LEFT_WRIST, :2])) < 0.05
    assert np.hypot(*(right[Hand.WRIST, :2] - pose[Pose.RIGHT_WRIST, :2])) < 0.05


def test_mirrored_input_keeps_the_persons_own_sides():
    image = cv2.imread(media.shared('body/arms_out_full_body__tfjs.jpg'))
    with LandmarkDetector('holistic', BODY_PARTS, static_image_mode=True, mirrored=True) as detector:
        detection = detector.process(cv2.flip(image, 1))
    pose = detection.landmarks['pose']
    # In the selfie view the person's left wrist is on the image's left, and still called LEFT.
    assert pose[Pose.LEFT_WRIST, 0] < pose[Pose.NOSE, 0] < pose[Pose.RIGHT_WRIST, 0]
    left = detection.landmarks['left_hand']
    assert left is not None and left[Hand.WRIST, 0] < 0.5


def test_hands_labels_follow_mediapipes_mirrored_convention():
    # MediaPipe's Hands assumes a mirrored image: its "Right" is the person's left hand
    # on an ordinary camera image, and the person's right hand on a selfie image.
    assert hands_side('Right', 0.5, mirrored=False) == 'left_hand'
    assert hands_side('Left', 0.5, mirrored=False) == 'right_hand'
    assert hands_side('Right', 0.5, mirrored=True) == 'right_hand'


def test_two_hands_with_the_same_label_are_told_apart_by_position():
    a, b = np.zeros((21, 4)), np.zeros((21, 4))
    a[:, 0], b[:, 0] = 0.2, 0.8
    sides = assign_hand_sides([('Right', 0.9, a), ('Right', 0.8, b)])
    assert sides['right_hand'] is a and sides['left_hand'] is b
    mirrored = assign_hand_sides([('Left', 0.9, a), ('Left', 0.8, b)], mirrored=True)
    assert mirrored['left_hand'] is a and mirrored['right_hand'] is b


def test_solution_and_parts_are_validated():
    with pytest.raises(PerceptionError, match="unknown solution 'iris'"):
        LandmarkDetector('iris')
    with pytest.raises(PerceptionError, match='solution pose cannot provide right_hand'):
        LandmarkDetector('pose', ('right_hand', 'pose'))


def test_a_non_image_is_refused(pose_detector):
    with pytest.raises(PerceptionError, match='BGR image'):
        pose_detector.process(np.zeros((10, 10), np.uint8))
