"""Calibration files in the camera_calibration / camera_info_manager format (perception/calibration.py)."""

import os

import pytest

from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.params import MISSING
from sk_tracking.perception.calibration import CalibrationError, load_calibration
from sk_tracking.perception.skeleton_config import skeleton_config

#: As camera_calibration's cameracalibrator.py writes it (ost.yaml), for a 1768x994 camera.
GOOD = """image_width: 1768
image_height: 994
camera_name: sports_cam
camera_matrix:
  rows: 3
  cols: 3
  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.1, 0.02, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [1480.0, 0.0, 879.0, 0.0, 0.0, 1490.0, 499.0, 0.0, 0.0, 0.0, 1.0, 0.0]
"""


def write(tmp_path, text, name='camera.yaml'):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_a_camera_calibration_file_gives_its_intrinsics(tmp_path):
    path = write(tmp_path, GOOD)
    for url in (path, 'file://' + path):
        model = load_calibration(url)
        assert model.size == (1768, 994)
        assert (model.fx, model.fy, model.cx, model.cy) == (1500.5, 1502.0, 880.25, 500.0)
        assert (model.distortion_model, model.distortion) == ('plumb_bob', (-0.1, 0.02, 0.0, 0.0, 0.0))
        assert 'sports_cam' in model.origin and path in model.origin


def test_the_minimal_file_is_size_and_camera_matrix(tmp_path):
    model = load_calibration(write(tmp_path, 'image_width: 640\nimage_height: 480\ncamera_matrix: '
                                             '{rows: 3, cols: 3, data: [500, 0, 320, 0, 500, 240, 0, 0, 1]}\n'))
    assert (model.fx, model.cx, model.distortion) == (500.0, 320.0, ())


def bad(change):
    """GOOD with one line replaced (old -> new)."""
    old, new = change
    assert old in GOOD
    return GOOD.replace(old, new)


@pytest.mark.parametrize('change, match', [
    (('image_width: 1768', 'image_width: 0'), 'image_width must be a whole number of pixels > 0, got 0'),
    (('image_width: 1768', 'image_width: 17.5'), 'image_width must be a whole number'),
    (('image_height: 994', 'image_height: true'), 'image_height must be a whole number'),
    (('image_height: 994\n', ''), 'image_height is missing'),
    (('camera_name: sports_cam', 'camera_nmae: sports_cam'), "unknown key 'camera_nmae'"),
    (('camera_name: sports_cam', 'camera_name: [a]'), 'camera_name must be a string'),
    (('  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]', '  data: [1500.5, 0.0, 880.25]'),
     r'camera_matrix.data must be a list of 9 numbers'),
    (('  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]',
      '  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, .nan]'), 'finite numbers only'),
    (('  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]',
      '  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, "1"]'), 'finite numbers only'),
    (('  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]',
      '  data: [0.0, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]'), 'focal lengths'),
    (('  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]',
      '  data: [1500.5, 2.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]'), 'skew'),
    (('  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]',
      '  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 2.0]'), r'must be \[fx, 0, cx'),
    (('  data: [1500.5, 0.0, 880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]',
      '  data: [1500.5, 0.0, 2880.25, 0.0, 1502.0, 500.0, 0.0, 0.0, 1.0]'), 'principal point'),
    (('camera_matrix:\n  rows: 3', 'camera_matrix:\n  rows: 4'), 'camera_matrix must be 3x3'),
    (('camera_matrix:\n  rows: 3\n  cols: 3\n', 'camera_matrix:\n'), 'camera_matrix must be a mapping'),
    (('distortion_model: plumb_bob', 'distortion_model: fisheye'), 'distortion_model must be one of'),
    (('distortion_model: plumb_bob', 'distortion_model: equidistant'), 'equidistant takes 4 coefficients, got 5'),
    (('  cols: 5\n  data: [-0.1, 0.02, 0.0, 0.0, 0.0]', '  cols: 3\n  data: [-0.1, 0.02, 0.0]'),
     'plumb_bob takes 4 or 5 or 8 coefficients, got 3'),
    (('  rows: 1\n', '  rows: 2\n'), 'distortion_coefficients must be 1 row'),
    (('  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]', '  data: [2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]'),
     'rectification_matrix must be a rotation'),
    (('0.0, 0.0, 1.0, 0.0]', '0.0, 0.0, 0.0, 0.0]'), 'projection_matrix must be'),
    (('image_width: 1768', 'image_width: 1768\nimage_width: 1768'), 'image_width'),   # twice: strict YAML
])
def test_a_bad_calibration_is_one_line_naming_parameter_file_and_key(tmp_path, change, match):
    path = write(tmp_path, bad(change))
    with pytest.raises(CalibrationError, match=match) as error:
        load_calibration(path)
    text = str(error.value)
    assert text.startswith('parameter camera_info_url: %s' % path), text
    assert '\n' not in text
    assert isinstance(error.value, ConfigurationError)   # build_or_exit: exit 2


def test_not_a_calibration(tmp_path):
    with pytest.raises(CalibrationError, match='not a calibration'):
        load_calibration(write(tmp_path, '- 1\n- 2\n'))
    with pytest.raises(CalibrationError, match='not valid YAML'):
        load_calibration(write(tmp_path, 'image_width: [\n'))
    with pytest.raises(CalibrationError, match='cannot read the camera calibration'):
        load_calibration(str(tmp_path / 'missing.yaml'))


def test_a_fifo_or_another_scheme_is_refused(tmp_path):
    fifo = str(tmp_path / 'fifo.yaml')
    os.mkfifo(fifo)
    with pytest.raises(CalibrationError, match='camera_info_url: .*fifo.yaml: cannot read'):
        load_calibration(fifo)
    for url in ('http://example.com/c.yaml', 'ftp://example.com/c.yaml'):
        with pytest.raises(CalibrationError, match='only file://, package:// URLs and plain paths'):
            load_calibration(url)
    for url in ('', 3, None, 'a\0b', str(tmp_path)):
        with pytest.raises(CalibrationError, match='parameter camera_info_url'):
            load_calibration(url)


def a_package(tmp_path, monkeypatch, name='my_camera'):
    """A ROS package ``name`` on ROS_PACKAGE_PATH (a package.xml is what rospkg looks for)."""
    root = tmp_path / 'src' / name
    (root / 'calibration').mkdir(parents=True)
    (root / 'package.xml').write_text('<package format="2"><name>%s</name><version>0.0.1</version>'
                                      '<description>x</description><maintainer email="a@b.c">a</maintainer>'
                                      '<license>MIT</license></package>' % name)
    monkeypatch.setenv('ROS_PACKAGE_PATH', str(tmp_path / 'src'))
    return root


def test_a_package_url_is_read_from_the_package_as_camera_info_manager_finds_it(tmp_path, monkeypatch):
    pytest.importorskip('rospkg')
    root = a_package(tmp_path, monkeypatch)
    (root / 'calibration' / 'front.yaml').write_text(GOOD)
    model = load_calibration('package://my_camera/calibration/front.yaml')
    assert (model.width, model.fx, model.cy) == (1768, 1500.5, 500.0)
    assert str(root / 'calibration' / 'front.yaml') in model.origin


def test_this_packages_own_calibration_by_package_url():
    pytest.importorskip('rospkg')
    model = load_calibration('package://sk_tracking/test/data/camera_half_res.yaml')
    assert model.width > 0 and model.fx > 0


@pytest.mark.parametrize('url, words', [
    ('package://no_such_package_here/c.yaml', 'no ROS package no_such_package_here on ROS_PACKAGE_PATH'),
    ('package://my_camera', 'package://PKG/path/in/it'),
    ('package://my_camera/', 'package://PKG/path/in/it'),
    ('package:///c.yaml', 'package://PKG/path/in/it'),
    ('package://my_camera/calibration/missing.yaml', 'missing.yaml: cannot read the camera calibration'),
])
def test_a_package_url_that_does_not_resolve_is_one_line_naming_the_parameter(tmp_path, monkeypatch, url, words):
    pytest.importorskip('rospkg')
    a_package(tmp_path, monkeypatch)
    with pytest.raises(CalibrationError, match='parameter camera_info_url: ') as error:
        load_calibration(url)
    assert words in str(error.value) and '\n' not in str(error.value), str(error.value)
    assert isinstance(error.value, ConfigurationError)  # build_or_exit: exit 2


def test_the_skeleton_parameters_load_the_calibration(tmp_path):
    path = write(tmp_path, GOOD)
    config = skeleton_config(lambda name: {'camera_info_url': path}.get(name, MISSING))
    assert config.calibration.fx == 1500.5
    assert skeleton_config(lambda name: MISSING).calibration is None
    with pytest.raises(CalibrationError, match='parameter camera_info_url'):
        skeleton_config(lambda name: {'camera_info_url': str(tmp_path / 'nope.yaml')}.get(name, MISSING))
    with pytest.raises(ConfigurationError, match='parameter camera_info_topic'):
        skeleton_config(lambda name: {'camera_info_topic': 'a b'}.get(name, MISSING))
