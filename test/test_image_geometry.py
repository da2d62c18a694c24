"""Normalised image points (the fingertip Path) and the pinhole K (hand_centre/camera_info)."""

import math

import pytest

from sk_tracking.perception.image_geometry import ImageGeometryError, normalised_points, pinhole_matrices


def test_normalised_points_are_fractions_of_the_image():
    assert normalised_points([(320, 240), (0, 480), (640, 0)], 640, 480) == [(0.5, 0.5), (0.0, 1.0), (1.0, 0.0)]


def test_normalised_points_refuse_an_empty_image():
    with pytest.raises(ImageGeometryError, match='image size'):
        normalised_points([(1, 1)], 0, 480)


def test_pinhole_k_from_size_and_field_of_view():
    k, p = pinhole_matrices(640, 480, 90.0)
    # 90 degrees: the image's half width is one focal length.
    assert k == pytest.approx([320.0, 0.0, 320.0, 0.0, 320.0, 240.0, 0.0, 0.0, 1.0])
    assert p == pytest.approx([320.0, 0.0, 320.0, 0.0, 0.0, 320.0, 240.0, 0.0, 0.0, 0.0, 1.0, 0.0])
    k60, _ = pinhole_matrices(640, 480, 60.0)
    assert k60[0] == pytest.approx(320.0 / math.tan(math.radians(30.0)))
    assert any(k) and k[8] == 1.0


@pytest.mark.parametrize('fov', [0.0, 180.0, -5.0, float('nan'), 'wide'])
def test_pinhole_refuses_a_field_of_view_out_of_range(fov):
    with pytest.raises(ImageGeometryError, match='horizontal_fov_deg'):
        pinhole_matrices(640, 480, fov)


def test_pinhole_refuses_an_empty_image():
    with pytest.raises(ImageGeometryError, match='image size'):
        pinhole_matrices(640, 0, 60.0)
