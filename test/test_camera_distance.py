"""The person of the demo's video stands 5-7 m from the camera, cropped or not, from a calibration too (#24).

The registry video (Sports2D's demo, 1768x994; make demo plays it cropped to the person,
config/demo_performance.yaml's roi 350,0,650,500) shows a man doing jumping jacks on a box
about 6.5 m away; later a woman walks and a man runs through the uncropped picture (MediaPipe's
pose then follows them), so the uncropped frames are judged on the frames whose hips lie in
the crop. The skeleton's distance is fitted from the camera model: a crop must keep the full
image's focal length (its field of view is not the full 60 degrees) and move the principal
point, a calibration file at another resolution of the same picture is scaled to the frames.
"""

import cv2
import numpy as np
import pytest

import media
from sk_tracking.perception.calibration import load_calibration
from sk_tracking.perception.camera_model import FrameIntrinsics
from sk_tracking.perception.landmark_detector import LandmarkDetector
from sk_tracking.perception.landmarks import Pose
from sk_tracking.perception.performance import load_performance
from sk_tracking.perception.skeleton import SkeletonBuilder
from sk_tracking.perception.source_registry import open_source
from sk_tracking.perception.sources import crop, crop_region

#: Every how many frames of the video a frame is looked at.
STRIDE = 5
#: The person's distance, metres (the demo's camera: 60 degrees across the full width).
NEAR_M, FAR_M = 5.0, 7.0
#: Focal length of the calibration below, at half the video's resolution (884x497), pixels:
#: a little longer than 60 degrees' 765.6, so its distances are 800 / 765.6 longer.
HALF_FX = 800.0


def demo_roi():
    return load_performance(media.ROOT + '/config/demo_performance.yaml').segments[0].roi


@pytest.fixture(scope='module')
def frames():
    with open_source(media.registry('sports2d_demo.mp4')) as source:
        images = [frame.image for frame in source if frame.index % STRIDE == 0]
    assert images[0].shape[:2] == (994, 1768)
    return images


def detections(images, roi):
    found = []
    with LandmarkDetector('pose', ('pose',)) as detector:
        for image in images:
            found.append((detector.process(crop(image, roi)), crop_region(image.shape, roi)))
    return found


def on_the_box(found, roi):
    """The uncropped detections of the man on the box: hips inside the crop ``roi``."""
    x, y, w, h = roi
    kept = []
    for detection, region in found:
        pose = detection.landmarks.get('pose')
        if pose is not None:
            u, v = (pose[Pose.LEFT_HIP, :2] + pose[Pose.RIGHT_HIP, :2]) / 2 * [detection.width, detection.height]
            if x <= u < x + w and y <= v < y + h:
                kept.append((detection, region))
                continue
        kept.append((None, region))
    return kept


@pytest.fixture(scope='module')
def full_frames(frames):
    return on_the_box(detections(frames, None), demo_roi())


@pytest.fixture(scope='module')
def cropped_frames(frames):
    return detections(frames, demo_roi())


def roots(found, intrinsics):
    """Frame number -> the person's hips (optical frame, metres), for the frames that place them."""
    builder = SkeletonBuilder(60.0, 'optical')
    out = {}
    for i, (detection, region) in enumerate(found):
        if detection is None:
            continue
        skeleton = builder.build(detection, intrinsics.for_frame(detection.width, detection.height, region))
        if skeleton is not None and skeleton.root is not None:
            out[i] = skeleton.root
    assert len(out) >= 10, '%d of %d frames placed' % (len(out), len(found))
    return out


def depths(found, intrinsics):
    return np.array([root[2] for root in roots(found, intrinsics).values()])


@pytest.fixture
def half_calibration(tmp_path):
    path = tmp_path / 'half.yaml'
    path.write_text('image_width: 884\nimage_height: 497\ncamera_name: half\n'
                    'camera_matrix: {rows: 3, cols: 3, data: [%r, 0, 442, 0, %r, 248.5, 0, 0, 1]}\n'
                    'distortion_model: plumb_bob\n'
                    'distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n' % (HALF_FX, HALF_FX))
    return load_calibration(str(path))


def test_the_uncropped_video_places_the_person_5_to_7_m_away(full_frames):
    measured = depths(full_frames, FrameIntrinsics(60.0))
    print('uncropped: median %.2f m over %d frames' % (np.median(measured), len(measured)))
    assert NEAR_M < np.median(measured) < FAR_M, np.median(measured)


def test_the_cropped_video_places_the_person_5_to_7_m_away(cropped_frames):
    measured = depths(cropped_frames, FrameIntrinsics(60.0))
    print('cropped (roi %s): median %.2f m, %.2f-%.2f' % (demo_roi(), np.median(measured), measured.min(),
                                                          measured.max()))
    assert NEAR_M < np.median(measured) < FAR_M, np.median(measured)
    # The crop's own 60 degrees would put them 650 / 1768 as far: the bug of issue #24.
    builder = SkeletonBuilder(60.0, 'optical')
    wrong = [builder.build(d).depth_m for d, _ in cropped_frames if d is not None and builder.build(d) is not None]
    assert np.median(wrong) < 3.0


def test_a_calibration_of_half_the_resolution_is_scaled_to_the_frames(cropped_frames, full_frames,
                                                                      half_calibration):
    by_fov = depths(cropped_frames, FrameIntrinsics(60.0))
    calibrated = depths(cropped_frames, FrameIntrinsics(60.0, half_calibration))
    print('calibrated: cropped median %.2f m' % np.median(calibrated))
    assert NEAR_M < np.median(calibrated) < FAR_M, np.median(calibrated)
    # The calibration's focal length, not the field of view's: distances grow by its ratio.
    ratio = np.median(calibrated / by_fov)
    assert ratio == pytest.approx(HALF_FX / (442 / np.tan(np.radians(30.0))), rel=0.01)
    assert NEAR_M < np.median(depths(full_frames, FrameIntrinsics(60.0, half_calibration))) < FAR_M


def test_the_crop_sees_the_person_where_the_full_picture_does(full_frames, cropped_frames):
    """Frame by frame, cropped and uncropped: the same distance (the focal length) and the same
    bearing (the principal point moves with the crop)."""
    full, cropped = roots(full_frames, FrameIntrinsics(60.0)), roots(cropped_frames, FrameIntrinsics(60.0))
    both = sorted(set(full) & set(cropped))
    assert len(both) >= 10, both
    ratio = np.median([cropped[i][2] / full[i][2] for i in both])
    print('cropped / uncropped distance: median %.3f over %d frames' % (ratio, len(both)))
    assert 0.9 < ratio < 1.1, ratio
    bearing = {name: np.degrees([np.arctan2(r[i][0], r[i][2]) for i in both]) for name, r in
               (('full', full), ('cropped', cropped))}
    print('bearing: full %.1f deg, cropped %.1f deg (median)' % (np.median(bearing['full']),
                                                                 np.median(bearing['cropped'])))
    assert abs(np.median(bearing['cropped'] - bearing['full'])) < 2.0, bearing
