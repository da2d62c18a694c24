"""HolisticReader refuses landmark values no real detection has (issue #17), and lets every
value MediaPipe really emits on real people through."""

import glob
import os

import numpy as np
import pytest
from media import SHARED_MEDIA, registry, shared

from sk_tracking.perception.layout import XY_RANGE, Z_ABS_MAX, Layout, LayoutError

LAYOUT = Layout(('right_hand', 'left_hand', 'pose'))


def person():
    """A plausible frame: a right hand and a pose in the middle of the image."""
    rng = np.random.default_rng(5)
    hand = np.column_stack([rng.uniform(0.4, 0.6, (21, 2)), rng.uniform(-0.05, 0.05, 21), np.zeros(21)])
    pose = np.column_stack([rng.uniform(0.2, 0.8, (33, 2)), rng.uniform(-0.5, 0.5, 33), rng.uniform(0, 1, 33)])
    return {'right_hand': hand, 'left_hand': None, 'pose': pose}


def message(landmarks):
    from sk_tracking.msg import Holistic
    h_key, present = LAYOUT.pack(landmarks)
    msg = Holistic()
    msg.parts, msg.present, msg.H_Key = list(LAYOUT.parts), present, h_key.tolist()
    msg.width, msg.height = 640, 480
    return msg


def reader():
    from sk_tracking.ros.convert import HolisticReader
    return HolisticReader()


def test_a_plausible_frame_reads():
    layout, landmarks = reader().read(message(person()))
    assert layout == LAYOUT and landmarks['left_hand'] is None


@pytest.mark.parametrize('value', [1e308, 1000.0, -5.0])
def test_every_value_the_same_out_of_range_number_is_refused(value):
    frame = {part: np.full((n, 4), value) for part, n in (('right_hand', 21), ('left_hand', 21), ('pose', 33))}
    with pytest.raises(LayoutError, match='outside'):
        reader().read(message(frame))


def test_every_value_zero_but_flagged_present_is_refused():
    frame = {part: np.zeros((n, 4)) for part, n in (('right_hand', 21), ('left_hand', 21), ('pose', 33))}
    with pytest.raises(LayoutError, match='part right_hand is flagged present but every x and y is 0'):
        reader().read(message(frame))


def test_a_zero_filled_part_among_real_ones_is_refused():
    frame = person()
    frame['pose'] = np.zeros((33, 4))
    with pytest.raises(LayoutError, match='part pose is flagged present but every x and y is 0'):
        reader().read(message(frame))


def test_a_part_with_one_coordinate_at_zero_is_a_detection():
    frame = person()
    frame['right_hand'][0, :2] = 0.0  # a wrist in the image corner
    reader().read(message(frame))


@pytest.mark.parametrize('part, column, value, text', [
    ('right_hand', 0, 1.6, 'part right_hand: x of landmark 4 is 1.6, outside [-0.5, 1.5]'),
    ('right_hand', 1, -0.6, 'part right_hand: y of landmark 4 is -0.6, outside [-0.5, 1.5]'),
    ('right_hand', 2, 1.2, 'part right_hand: z of landmark 4 is 1.2, outside [-1, 1]'),
    ('pose', 0, -7.5, 'part pose: x of landmark 4 is -7.5, outside [-7, 8]'),
    ('pose', 1, 320.0, 'part pose: y of landmark 4 is 320, outside [-7, 8]'),
    ('pose', 2, -5.5, 'part pose: z of landmark 4 is -5.5, outside [-5, 5]'),
    ('pose', 3, 1.01, 'part pose: visibility of landmark 4 is 1.01, outside [0, 1]'),
    ('pose', 3, -0.01, 'part pose: visibility of landmark 4 is -0.01, outside [0, 1]'),
    ('right_hand', 3, 2.0, 'part right_hand: visibility of landmark 4 is 2, outside [0, 1]')])
def test_each_bound_alone_refuses_a_value_just_past_it(part, column, value, text):
    frame = person()
    frame[part][4, column] = value
    with pytest.raises(LayoutError) as info:
        reader().read(message(frame))
    assert str(info.value) == text


@pytest.mark.parametrize('part, column, value', [
    ('right_hand', 0, 1.5), ('right_hand', 1, -0.5), ('right_hand', 2, -1.0), ('pose', 1, 8.0),
    ('pose', 0, -7.0), ('pose', 2, 5.0), ('pose', 3, 0.0), ('pose', 3, 1.0)])
def test_values_on_the_bounds_are_accepted(part, column, value):
    frame = person()
    frame[part][4, column] = value
    reader().read(message(frame))


def test_read_or_warn_drops_an_out_of_range_message_with_a_throttled_warning(monkeypatch):
    import rospy
    warnings = []
    monkeypatch.setattr(rospy, 'logwarn_throttle', lambda period, text: warnings.append((period, text)))
    frame = person()
    frame['pose'][:, 1] = 1000.0
    assert reader().read_or_warn(message(frame), 'H_Topic') is None
    assert warnings == [(5.0, 'dropping malformed Holistic message on H_Topic: part pose: y of landmark 0 '
                              'is 1000, outside [-7, 8]')]


# --- what MediaPipe really emits: none of it may be dropped ------------------------------

def _shared_stills():
    if not os.path.isdir(SHARED_MEDIA):
        return []
    return sorted(glob.glob(os.path.join(SHARED_MEDIA, '*', '*.jpg')) + glob.glob(os.path.join(SHARED_MEDIA, '*', '*.png')))


def _check_every_part(detection, solution):
    layout = Layout([p for p in ('right_hand', 'left_hand', 'pose', 'face') if p in detection.landmarks])
    found = {p: a for p, a in detection.landmarks.items() if a is not None}
    layout.check_ranges(detection.landmarks)  # raises on a value a real person gave
    return found


@pytest.mark.parametrize('solution, parts, minimum', [
    ('holistic', ('right_hand', 'left_hand', 'pose', 'face'), 15), ('hands', ('right_hand', 'left_hand'), 4)])
def test_mediapipe_on_every_shared_still_is_in_range(solution, parts, minimum):
    import cv2
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    stills = _shared_stills()
    if not stills:
        shared('body')  # skips with the reason
    n_found = 0
    with LandmarkDetector(solution, parts, static_image_mode=True) as detector:
        for path in stills:
            n_found += len(_check_every_part(detector.process(cv2.imread(path)), solution))
    assert n_found >= minimum


def test_mediapipe_on_close_crops_is_in_range():
    """Head-and-shoulders crops: pose predicts the legs far outside the image (y up to 4.4)."""
    import cv2
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    images = [registry('astronaut.png')]
    if os.path.isdir(SHARED_MEDIA):
        images.append(shared('body/arms_down__sports2d_f0.jpg'))
    worst_y = 0.0
    with LandmarkDetector('holistic', ('right_hand', 'left_hand', 'pose', 'face'), static_image_mode=True) as det:
        for path in images:
            image = cv2.imread(path)
            height, width = image.shape[:2]
            for fraction in (1.0, 0.6, 0.45, 0.35):
                crop = image[:int(height * fraction)]
                for piece in (crop, crop[:, :width // 2], crop[:, width // 2:]):
                    found = _check_every_part(det.process(np.ascontiguousarray(piece)), 'holistic')
                    if 'pose' in found:
                        worst_y = max(worst_y, float(found['pose'][:, 1].max()))
    assert worst_y > 2.0, 'the crops no longer show landmarks far outside the image: %.2f' % worst_y
    assert worst_y <= XY_RANGE['pose'][1]


@pytest.mark.slow
def test_mediapipe_on_registry_video_frames_is_in_range():
    import cv2
    from sk_tracking.perception.landmark_detector import LandmarkDetector
    capture = cv2.VideoCapture(registry('sports2d_demo.mp4'))
    n_pose = 0
    with LandmarkDetector('holistic', ('right_hand', 'left_hand', 'pose', 'face')) as det:
        for i in range(150):
            ok, frame = capture.read()
            if not ok:
                break
            if i % 3:
                continue
            n_pose += 'pose' in _check_every_part(det.process(frame), 'holistic')
    capture.release()
    assert n_pose >= 20


def test_bounds_cover_every_part():
    assert set(XY_RANGE) == set(Z_ABS_MAX) == {'right_hand', 'left_hand', 'pose', 'face'}
