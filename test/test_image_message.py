"""Which sensor_msgs/Image messages the perception nodes use (issue #26: width 0 ended them).

``image_message_problem`` on the fields alone; ``image_source.to_bgr`` on real messages
through cv_bridge.
"""

import numpy as np
import pytest

from sk_tracking.perception.image_message import ENCODINGS, MAX_PIXELS, MAX_SIDE_PX, image_message_problem


@pytest.mark.parametrize('fields, words', [
    ((0, 0, 'bgr8', 0, 0), 'width and height'),
    ((0, 4, 'bgr8', 0, 0), 'width and height'),
    ((4, -1, 'bgr8', 12, 0), 'width and height'),
    ((MAX_SIDE_PX + 1, 1, 'mono8', MAX_SIDE_PX + 1, MAX_SIDE_PX + 1), 'larger'),
    ((4097, 4096, 'mono8', 4097, 4097 * 4096), 'larger'),
    ((4, 4, '16UC1', 8, 32), "encoding '16UC1'"),
    ((4, 4, '', 12, 48), "encoding ''"),
    ((4, 4, 'bgr8', 11, 44), 'step 11'),
    ((4, 4, 'bgr8', 16, 64), 'step 16'),
    ((4, 4, 'bgr8', 12, 0), '0 data bytes'),
    ((4, 4, 'bgr8', 12, 47), '47 data bytes'),
    ((4, 4, 'bgr8', 12, 49), '49 data bytes'),
])
def test_unusable_fields_are_named(fields, words):
    assert words in image_message_problem(*fields)


@pytest.mark.parametrize('encoding', sorted(ENCODINGS))
def test_every_supported_encoding_of_the_right_size_is_usable(encoding):
    channels, depth = ENCODINGS[encoding]
    assert image_message_problem(6, 4, encoding, 6 * channels * depth, 4 * 6 * channels * depth) == ''


def test_the_largest_image_is_usable():
    side = int(MAX_PIXELS ** 0.5)
    assert image_message_problem(side, side, 'mono8', side, side * side) == ''


# -- through cv_bridge --

def message(width, height, encoding='bgr8', step=None, data=None):
    from sensor_msgs.msg import Image
    msg = Image(width=width, height=height, encoding=encoding)
    channels, depth = ENCODINGS.get(encoding, (3, 1))
    msg.step = width * channels * depth if step is None else step
    msg.data = bytes(msg.step * height) if data is None else data
    return msg


@pytest.fixture(scope='module')
def bridge():
    from cv_bridge import CvBridge
    return CvBridge()


@pytest.mark.parametrize('encoding', sorted(ENCODINGS))
def test_to_bgr_gives_a_bgr8_image_for_every_supported_encoding(bridge, encoding):
    from sk_tracking.ros.image_source import to_bgr
    image = to_bgr(bridge, message(6, 4, encoding))
    assert image.shape == (4, 6, 3) and image.dtype == np.uint8


@pytest.mark.parametrize('msg_args', [
    dict(width=0, height=0), dict(width=0, height=0, encoding=''), dict(width=8, height=8, encoding='32FC1'),
    dict(width=8, height=8, data=b''), dict(width=8, height=8, step=20),
])
def test_to_bgr_refuses_with_one_message(bridge, msg_args):
    from sk_tracking.ros.image_source import TopicImageError, to_bgr
    with pytest.raises(TopicImageError):
        to_bgr(bridge, message(**msg_args))
