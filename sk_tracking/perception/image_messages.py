"""Images out of recorded sensor_msgs/Image and CompressedImage messages, without ROS.

A bag read back with rosbag gives message objects; these functions only read their
fields (``encoding``, ``width``, ``height``, ``step``, ``data``, ``is_bigendian`` of an
Image; ``format`` and ``data`` of a CompressedImage), so the library needs neither
rospy nor cv_bridge to turn them into the BGR arrays MediaPipe is given. The live
image topics decode CompressedImage messages here too, and :func:`encode_jpeg` makes the
bytes of the CompressedImage the nodes send.
"""

from typing import Any

import numpy as np

from sk_tracking.core.errors import DataError
from sk_tracking.perception.image_message import compressed_image_problem

#: The ``format`` of the CompressedImage messages sent (image_transport's compressed plugin's).
JPEG_FORMAT = 'bgr8; jpeg compressed bgr8'
#: JPEG quality of the images sent, 1-100 (image_transport's default is 80).
JPEG_QUALITY = 80

#: Image encodings read, and their channel count.
ENCODINGS = {'bgr8': 3, 'rgb8': 3, 'bgra8': 4, 'rgba8': 4, 'mono8': 1, '8UC1': 1, '8UC3': 3}


class ImageConversionError(DataError):
    """A message does not hold an image this module can read; the message says why."""


def image_from_message(msg: Any) -> np.ndarray:
    """The BGR uint8 image of an Image or CompressedImage message.

    Args:
        msg: an object with an Image's fields (``encoding``...) or a CompressedImage's
            (``format``, ``data``).

    Returns:
        numpy uint8 array (height, width, 3).

    Raises:
        ImageConversionError: on an encoding other than :data:`ENCODINGS`, a data size that
            does not match the image size, compressed bytes that
            :func:`~sk_tracking.perception.image_message.compressed_image_problem` refuses
            (no JPEG or PNG, a size out of bounds) or that do not decode.
    """
    import cv2
    data = msg.data if isinstance(msg.data, (bytes, bytearray)) else bytes(bytearray(msg.data))
    if hasattr(msg, 'format') and not hasattr(msg, 'encoding'):
        problem = compressed_image_problem(msg.format, data)
        if problem:
            raise ImageConversionError('compressed image: %s' % problem)
        image = cv2.imdecode(np.frombuffer(data, np.uint8), cv2.IMREAD_COLOR)
        if image is None or image.ndim != 3 or not image.size:
            raise ImageConversionError('compressed image (format %r, %d bytes) does not decode'
                                    % (msg.format[:60], len(data)))
        return image
    encoding = msg.encoding
    if encoding not in ENCODINGS:
        raise ImageConversionError('image encoding %r is not read (only %s)' % (encoding, ', '.join(ENCODINGS)))
    channels = ENCODINGS[encoding]
    height, width, step = int(msg.height), int(msg.width), int(msg.step)
    if step < width * channels or len(data) < step * height or height < 1 or width < 1:
        raise ImageConversionError('a %dx%d %s image needs %d bytes in rows of %d, got %d bytes in rows of %d'
                                % (width, height, encoding, width * channels * height, width * channels,
                                   len(data), step))
    rows = np.frombuffer(data, np.uint8)[:step * height].reshape(height, step)
    image = rows[:, :width * channels].reshape(height, width, channels)
    if channels == 1:
        return cv2.cvtColor(image, cv2.COLOR_GRAY2BGR)
    if encoding == 'rgb8':
        return cv2.cvtColor(image, cv2.COLOR_RGB2BGR)
    if encoding == 'bgra8':
        return cv2.cvtColor(image, cv2.COLOR_BGRA2BGR)
    if encoding == 'rgba8':
        return cv2.cvtColor(image, cv2.COLOR_RGBA2BGR)
    return image.copy()


def encode_jpeg(image: np.ndarray, quality: int = JPEG_QUALITY) -> bytes:
    """The JPEG bytes of a BGR uint8 image (a CompressedImage's ``data``, format :data:`JPEG_FORMAT`).

    Raises:
        ImageConversionError: OpenCV could not encode it.
    """
    import cv2
    ok, data = cv2.imencode('.jpg', image, [int(cv2.IMWRITE_JPEG_QUALITY), int(quality)])
    if not ok:
        raise ImageConversionError('OpenCV could not encode a %s image as JPEG' % (getattr(image, 'shape', None),))
    return data.tobytes()
