"""The camera model's arithmetic: crops, resizes, the size rule, CameraInfo fields, distortion (camera_model.py)."""

import math

import cv2
import numpy as np
import pytest

from sk_tracking.perception.camera_model import (CameraModel, CameraModelError, FrameIntrinsics, camera_info_topic_for,
                                                 model_from_camera_info)
from sk_tracking.perception.sources import Region, crop, crop_region


def project(model, xyz):
    """Pixels of optical-frame points through an ideal pinhole ``model``."""
    xyz = np.asarray(xyz, np.float64)
    return np.column_stack([model.fx * xyz[:, 0] / xyz[:, 2] + model.cx, model.fy * xyz[:, 1] / xyz[:, 2] + model.cy])


POINTS = np.array([[0.3, -0.2, 4.0], [-1.1, 0.7, 6.5], [0.0, 0.0, 2.0]])


def test_field_of_view_spans_the_full_width():
    model = CameraModel.from_fov(1768, 994, 60.0)
    assert model.fx == model.fy == pytest.approx(884.0 / math.tan(math.radians(30.0)))
    assert (model.cx, model.cy) == (884.0, 497.0)
    assert model.k == pytest.approx([model.fx, 0, 884, 0, model.fx, 497, 0, 0, 1])
    assert model.p[3] == 0.0 and model.p[10] == 1.0
    for fov in (0.0, 180.0, float('nan'), 'wide'):
        with pytest.raises(CameraModelError, match='horizontal_fov_deg'):
            CameraModel.from_fov(640, 480, fov)


def test_a_crop_sees_the_same_rays_through_a_shifted_principal_point():
    full = CameraModel.from_fov(1768, 994, 60.0)
    crop_model = full.cropped(350, 0, 650, 500)
    assert (crop_model.fx, crop_model.fy) == (full.fx, full.fy)
    assert (crop_model.cx, crop_model.cy, crop_model.size) == (884.0 - 350, 497.0, (650, 500))
    # A point's pixel in the crop is its pixel in the full image less the crop's offset.
    np.testing.assert_allclose(project(crop_model, POINTS), project(full, POINTS) - [350, 0])
    # Not the crop's own "60 degrees across 650 px": that focal length is 2.7 times shorter.
    assert full.fx / CameraModel.from_fov(650, 500, 60.0).fx == pytest.approx(1768 / 650)


def test_a_resize_scales_focal_lengths_and_principal_point():
    full = CameraModel(1768, 994, 1500.0, 1490.0, 870.0, 510.0)
    half = full.resized(884, 497)
    assert (half.fx, half.fy, half.cx, half.cy) == (750.0, 745.0, 435.0, 255.0)
    np.testing.assert_allclose(project(half, POINTS), project(full, POINTS) / 2)


def test_size_rule_scales_the_same_aspect_ratio_and_refuses_another():
    calibrated = CameraModel(884, 497, 800.0, 800.0, 442.0, 248.5, origin='calibration x.yaml')
    assert calibrated.fitted_to(884, 497) is calibrated
    doubled = calibrated.fitted_to(1768, 994)
    assert (doubled.fx, doubled.cx, doubled.cy) == (1600.0, 884.0, 497.0)
    with pytest.raises(CameraModelError, match=r'calibration x.yaml\) is for 884x497 images, the frames are 640x480'):
        calibrated.fitted_to(640, 480)


def test_for_frame_fits_the_full_picture_then_crops():
    calibrated = CameraModel(884, 497, 800.0, 800.0, 442.0, 248.5)
    frame = calibrated.for_frame(650, 500, Region(350, 0, 1768, 994))
    assert (frame.fx, frame.cx, frame.cy, frame.size) == (1600.0, 884.0 - 350, 497.0, (650, 500))
    assert calibrated.for_frame(884, 497) is calibrated
    with pytest.raises(CameraModelError, match='aspect ratio'):
        calibrated.for_frame(650, 500, Region(0, 0, 1000, 1000))


def test_without_calibration_the_field_of_view_belongs_to_the_full_image():
    intrinsics = FrameIntrinsics(60.0)
    cropped = intrinsics.for_frame(650, 500, Region(350, 0, 1768, 994))
    assert cropped == CameraModel.from_fov(1768, 994, 60.0).cropped(350, 0, 650, 500)
    assert intrinsics.for_frame(650, 500) == CameraModel.from_fov(650, 500, 60.0)   # no crop: the image is the picture
    calibrated = CameraModel(1768, 994, 1400.0, 1400.0, 884.0, 497.0)
    intrinsics.set_calibration(calibrated)
    assert intrinsics.for_frame(650, 500, Region(350, 0, 1768, 994)).cx == 884.0 - 350
    assert intrinsics.for_frame(650, 500, Region(350, 0, 1768, 994)).fx == 1400.0
    with pytest.raises(CameraModelError, match='horizontal_fov_deg'):
        FrameIntrinsics(0.0)


def test_crop_regions_add_up_and_match_the_crop():
    image = np.zeros((994, 1768, 3), np.uint8)
    assert crop_region(image.shape) is None and crop_region(image.shape, None) is None
    assert crop_region(image.shape, (350, 0, 650, 500)) == Region(350, 0, 1768, 994)
    assert crop_region(image.shape, (350, 0, 650, 500), (10, 20, 100, 100)) == Region(360, 20, 1768, 994)
    image[20, 360] = 255
    assert crop(crop(image, (350, 0, 650, 500)), (10, 20, 100, 100))[0, 0, 0] == 255


def test_camera_info_fields_with_roi_and_binning():
    k = [1600.0, 0.0, 884.0, 0.0, 1600.0, 497.0, 0.0, 0.0, 1.0]
    model = model_from_camera_info(1768, 994, 'plumb_bob', [0.0] * 5, k)
    assert (model.fx, model.cx, model.size, model.distortion) == (1600.0, 884.0, (1768, 994), ())
    # The published image is the roi of the calibrated picture, binned 2x2.
    model = model_from_camera_info(1768, 994, 'plumb_bob', [], k, 2, 2, (350, 0, 650, 500))
    assert (model.fx, model.fy, model.cx, model.cy, model.size) == (800.0, 800.0, 267.0, 248.5, (325, 250))
    assert model_from_camera_info(640, 480, '', [], [0.0] * 9) is None    # ROS's "uncalibrated"


@pytest.mark.parametrize('fields, match', [
    (dict(k=[1.0] * 8), 'K must be 9'),
    (dict(k=[500, 0, 320, 0, 500, 240, 0, 0, float('nan')]), 'K must hold finite numbers'),
    (dict(k=[500, 3, 320, 0, 500, 240, 0, 0, 1]), 'no skew'),
    (dict(k=[-500, 0, 320, 0, 500, 240, 0, 0, 1]), 'focal lengths'),
    (dict(width=0), 'image size'),
    (dict(width=2 ** 32 - 1), 'image size'),
    (dict(k=[1e300, 0, 320, 0, 500, 240, 0, 0, 1]), 'focal lengths'),
    (dict(k=[500, 0, 1e300, 0, 500, 240, 0, 0, 1]), 'principal point'),
    (dict(distortion_model='unknown'), 'distortion model'),
    (dict(d=[0.1, 0.2, 0.0]), 'takes 4 or 5 or 8 coefficients, got 3'),
    (dict(roi=(600, 0, 100, 100)), 'roi'),
])
def test_camera_info_that_describes_no_camera_is_refused(fields, match):
    args = dict(width=640, height=480, distortion_model='plumb_bob', d=[], k=[500, 0, 320, 0, 500, 240, 0, 0, 1])
    args.update(fields)
    with pytest.raises(CameraModelError, match=match):
        model_from_camera_info(**args)


def test_camera_info_topic_beside_the_image():
    assert camera_info_topic_for('/camera/image_raw') == '/camera/camera_info'
    assert camera_info_topic_for('/topic_cam/rgb/image_rect_color') == '/topic_cam/rgb/camera_info'
    assert camera_info_topic_for('/image_raw') == '/camera_info'
    assert camera_info_topic_for('image_raw') == 'camera_info'
    # A compressed transport's CameraInfo is beside its base topic.
    assert camera_info_topic_for('/camera/image_raw/compressed') == '/camera/camera_info'
    assert camera_info_topic_for('/compressed') == '/camera_info'


@pytest.mark.parametrize('model_name, d', [('plumb_bob', [-0.28, 0.09, 0.001, -0.0005, 0.0]),
                                           ('rational_polynomial', [-0.2, 0.05, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0]),
                                           ('equidistant', [0.05, -0.01, 0.002, 0.0])])
def test_undistort_gives_the_ideal_pinhole_pixels(model_name, d):
    model = CameraModel(1280, 720, 900.0, 905.0, 650.0, 350.0, model_name, d)
    k, dist = np.array(model.k).reshape(3, 3), np.array(d)
    wide = np.array([[1.5, -0.8, 2.0], [-2.0, 1.0, 3.0], [0.3, 0.2, 4.0]])   # near the corners, where lenses bend
    points = wide.reshape(-1, 1, 3)
    if model_name == 'equidistant':
        distorted, _ = cv2.fisheye.projectPoints(points, np.zeros(3), np.zeros(3), k, dist)
    else:
        distorted, _ = cv2.projectPoints(points, np.zeros(3), np.zeros(3), k, dist)
    distorted = distorted.reshape(-1, 2)
    ideal = project(model, wide)
    assert np.abs(distorted - ideal).max() > 5.0        # the lens moves them visibly
    np.testing.assert_allclose(model.undistort(distorted), ideal, atol=0.05)
    # A crop keeps the coefficients: the same rays, the offset pixels.
    cropped = model.cropped(100, 50, 800, 600)
    np.testing.assert_allclose(cropped.undistort(distorted - [100, 50]), ideal - [100, 50], atol=0.05)
    # No distortion: the pixels as they are.
    plain = CameraModel(1280, 720, 900.0, 905.0, 650.0, 350.0)
    assert plain.undistort(distorted) is not None
    np.testing.assert_array_equal(plain.undistort(distorted), distorted)


def test_frames_say_where_they_were_cut():
    import media
    from sk_tracking.perception.source_registry import open_source
    video = media.registry('sports2d_demo.mp4')
    with open_source(video) as source:
        assert source.read().region is None                      # the full picture
    with open_source(video, roi='350,0,650,500') as source:
        frame = source.read()
    assert frame.region == Region(350, 0, 1768, 994) and frame.image.shape[:2] == (500, 650)
    # A performance's segment roi, then the source's own roi: the offsets add up.
    performance = 'performance:' + media.ROOT + '/config/demo_performance.yaml'
    with open_source(performance, roi='10,20,300,300') as source:
        regions = {frame.region for frame in source}
    assert regions == {Region(360, 20, 1768, 994), Region(1110, 20, 1768, 994)}   # the person, "person leaves"
