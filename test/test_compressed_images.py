"""Compressed image input and output (issue #24 item 2), without a ROS master.

Which sensor_msgs/CompressedImage bytes are decoded and which are refused before OpenCV
sees them (``image_message.compressed_image_problem``, used by
``image_messages.image_from_message`` and so by ``image_source.compressed_to_bgr``), the
type an image topic is read as (``image_topic_type``), the JPEG the nodes send
(``encode_jpeg``), and ``AnnotatedImagePublisher`` converting only for the topic someone
subscribes to. Real pixels: the registry's astronaut photo and, when present,
../shared/media's photos.
"""

import glob
import os

import cv2
import numpy as np
import pytest

from media import SHARED_MEDIA, registry

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.perception import image_message
from sk_tracking.perception.image_message import (COMPRESSED_TYPE, IMAGE_TYPE, MAX_SIDE_PX, compressed_image_problem,
                                                  compressed_size, image_topic_type)
from sk_tracking.perception.image_messages import (JPEG_FORMAT, ImageConversionError, encode_jpeg,
                                                   image_from_message)


class Compressed:
    """The two fields of a CompressedImage (the library reads no others)."""

    def __init__(self, fmt, data):
        self.format, self.data = fmt, data


@pytest.fixture(scope='module')
def photo():
    return cv2.imread(registry('astronaut.png'))


@pytest.fixture(scope='module')
def jpeg(photo):
    return encode_jpeg(photo)


@pytest.fixture(scope='module')
def png(photo):
    return cv2.imencode('.png', photo)[1].tobytes()


def with_png_size(png, width, height):
    """The PNG with its IHDR saying ``width`` x ``height`` (the pixels left as they are)."""
    return png[:16] + width.to_bytes(4, 'big') + height.to_bytes(4, 'big') + png[24:]


def with_jpeg_size(jpeg, width, height):
    """The JPEG with its start-of-frame segment saying ``width`` x ``height``."""
    i = jpeg.index(b'\xff\xc0')
    return jpeg[:i + 5] + height.to_bytes(2, 'big') + width.to_bytes(2, 'big') + jpeg[i + 9:]


# -- what is decoded --

@pytest.mark.parametrize('fmt', [JPEG_FORMAT, 'jpeg', 'rgb8; jpeg compressed bgr8', 'JPG', ''])
def test_a_real_jpeg_is_decoded_to_the_photo(photo, jpeg, fmt):
    image = image_from_message(Compressed(fmt, jpeg))
    assert image.shape == photo.shape and image.dtype == np.uint8
    # JPEG is lossy: close to the photo, not equal.
    assert np.abs(image.astype(int) - photo.astype(int)).mean() < 4


@pytest.mark.parametrize('fmt', ['png', 'bgr8; png compressed bgr8', ''])
def test_a_real_png_is_decoded_exactly(photo, png, fmt):
    assert np.array_equal(image_from_message(Compressed(fmt, png)), photo)


def test_a_mono_png_is_decoded_as_bgr(photo):
    mono = cv2.imencode('.png', cv2.cvtColor(photo, cv2.COLOR_BGR2GRAY))[1].tobytes()
    assert image_from_message(Compressed('mono8; png compressed mono8', mono)).shape == photo.shape


def test_compressed_size_reads_every_shared_photo_as_opencv_decodes_it():
    photos = sorted(glob.glob(os.path.join(SHARED_MEDIA, '*', '*.jpg')))
    if not photos:
        pytest.skip('../shared/media is absent (a fresh clone has no shared media)')
    for path in photos:
        with open(path, 'rb') as f:
            data = f.read()
        image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
        assert compressed_size(data) == (image.shape[1], image.shape[0]), path
        assert compressed_image_problem('jpeg', data) == '', path


def test_the_sent_jpeg_round_trips(photo):
    data = encode_jpeg(photo)
    assert data[:3] == b'\xff\xd8\xff' and len(data) < photo.size / 4
    assert image_from_message(Compressed(JPEG_FORMAT, data)).shape == photo.shape


# -- what is refused, and why --

#: A frame header (16 x 16) that comes only after the scan has started: not the image's.
SOF_AFTER_SCAN = b'\xff\xd8\xff\xda\x00\x02\xff\xc0\x00\x11\x08\x00\x10\x00\x10\x03' + bytes(100)


@pytest.mark.parametrize('fmt, data, words', [
    ('jpeg', b'', 'no data'),
    ('16UC1; compressedDepth png', 'png', 'is a depth image'),
    ('bmp', 'jpeg', 'names neither jpeg nor png'),
    ('png', 'jpeg', "says png but the data is a JPEG"),
    ('jpeg', 'png', "says jpeg but the data is a PNG"),
    ('jpeg', b'hello, not an image' * 10, 'neither a JPEG nor a PNG'),
    ('jpeg', SOF_AFTER_SCAN, 'JPEG header declares no image size'),
    ('jpeg', b'\xff\xd8\xff\xe0\x00\x10JFIF' + bytes(20), 'JPEG header declares no image size'),
    ('png', b'\x89PNG\r\n\x1a\n' + bytes(4), 'PNG header declares no image size'),
    (7, 'jpeg', 'not a string'),
])
def test_unusable_compressed_images_are_named(jpeg, png, fmt, data, words):
    data = {'jpeg': jpeg, 'png': png}.get(data, data)
    assert words in compressed_image_problem(fmt, data)
    with pytest.raises(ImageConversionError, match='compressed image'):
        image_from_message(Compressed(fmt, data))


@pytest.mark.parametrize('width, height', [(65535, 65535), (MAX_SIDE_PX + 1, 1), (4097, 4097), (0, 10)])
def test_a_declared_size_out_of_bounds_is_refused_before_decoding(png, jpeg, width, height):
    for fmt, data in (('png', with_png_size(png, width, height)), ('jpeg', with_jpeg_size(jpeg, width, height))):
        assert 'declares size %dx%d' % (width, height) in compressed_image_problem(fmt, data)


def test_a_real_jpeg_too_wide_is_refused_though_opencv_would_decode_it():
    wide = encode_jpeg(np.zeros((1, MAX_SIDE_PX + 1, 3), np.uint8))
    assert cv2.imdecode(np.frombuffer(wide, np.uint8), cv2.IMREAD_COLOR) is not None
    with pytest.raises(ImageConversionError, match='larger than'):
        image_from_message(Compressed('jpeg', wide))


def test_too_many_bytes_are_refused(monkeypatch, jpeg):
    monkeypatch.setattr(image_message, 'MAX_COMPRESSED_BYTES', len(jpeg) - 1)
    assert 'more than' in compressed_image_problem('jpeg', jpeg)


def test_bytes_that_look_right_but_do_not_decode_are_refused(png):
    broken = png[:33] + bytes(len(png) - 33)  # the header, then zeros where the pixels were
    assert compressed_image_problem('png', broken) == ''
    with pytest.raises(ImageConversionError, match='does not decode'):
        image_from_message(Compressed('png', broken))


# -- which type an image topic is read as --

@pytest.mark.parametrize('advertised, forced, expected', [
    (IMAGE_TYPE, False, IMAGE_TYPE),
    (COMPRESSED_TYPE, False, COMPRESSED_TYPE),
    (None, False, None),
    (None, True, COMPRESSED_TYPE),
    (COMPRESSED_TYPE, True, COMPRESSED_TYPE),
])
def test_the_topic_type_follows_the_master_unless_forced(advertised, forced, expected):
    assert image_topic_type(advertised, forced) == expected


@pytest.mark.parametrize('advertised, forced, words', [
    ('std_msgs/String', False, 'advertised as std_msgs/String'),
    ('sensor_msgs/CameraInfo', False, 'advertised as sensor_msgs/CameraInfo'),
    (IMAGE_TYPE, True, 'give topic:NAME'),
])
def test_a_topic_of_another_type_is_refused_naming_it(advertised, forced, words):
    with pytest.raises(ValueError, match=words):
        image_topic_type(advertised, forced)


@pytest.mark.parametrize('source', ['compressed:', 'compressed:  ', ' compressed:'])
def test_compressed_needs_a_topic_name(source):
    from sk_tracking.perception.publisher_config import publisher_config
    with pytest.raises(ParameterError, match='parameter source: compressed: must be followed'):
        publisher_config(lambda name: {'source': source}.get(name, MISSING))


# -- through the ROS messages --

def test_compressed_to_bgr_reads_a_sensor_msgs_compressed_image(photo, jpeg):
    from sensor_msgs.msg import CompressedImage
    from sk_tracking.ros.image_source import TopicImageError, compressed_to_bgr
    assert compressed_to_bgr(CompressedImage(format='jpeg', data=jpeg)).shape == photo.shape
    with pytest.raises(TopicImageError, match='neither a JPEG nor a PNG'):
        compressed_to_bgr(CompressedImage(format='jpeg', data=b'\x00' * 64))


class FakePublisher:
    """Stands in for a rospy.Publisher: a number of subscribers, the messages sent."""

    def __init__(self, connections):
        self.connections, self.sent = connections, []

    def get_num_connections(self):
        return self.connections

    def publish(self, msg):
        self.sent.append(msg)


def annotated(raw, compressed):
    from sk_tracking.ros.perception_node import AnnotatedImagePublisher
    publisher = object.__new__(AnnotatedImagePublisher)  # its rospy publishers need a master: fakes instead
    publisher.pub, publisher.compressed_pub, publisher._bridge = FakePublisher(raw), FakePublisher(compressed), None
    return publisher


def test_the_annotated_image_is_compressed_only_for_a_compressed_subscriber(photo, monkeypatch):
    from std_msgs.msg import Header

    from sk_tracking.ros import perception_node
    encoded = []
    monkeypatch.setattr(perception_node, 'encode_jpeg', lambda image: encoded.append(image) or encode_jpeg(image))
    header = Header(frame_id='camera')

    nobody = annotated(0, 0)
    assert not nobody.wanted
    raw_only = annotated(1, 0)
    assert raw_only.wanted
    raw_only.publish(photo, header)
    assert len(raw_only.pub.sent) == 1 and raw_only.compressed_pub.sent == [] and encoded == []

    compressed_only = annotated(0, 2)
    assert compressed_only.wanted
    compressed_only.publish(photo, header)
    assert compressed_only.pub.sent == [] and len(encoded) == 1
    (msg,) = compressed_only.compressed_pub.sent
    assert msg.format == JPEG_FORMAT and msg.header.frame_id == 'camera'
    assert image_from_message(msg).shape == photo.shape


def test_the_compressed_topic_is_image_transports_name():
    from sk_tracking.ros.perception_node import compressed_topic
    assert compressed_topic('annotated_image') == 'annotated_image/compressed'
    assert compressed_topic('/robot/gesture_image') == '/robot/gesture_image/compressed'
