"""Whether a sensor_msgs/Image's (or CompressedImage's) fields describe an image the perception nodes
can use, without ROS.

A hostile or broken publisher can send any width, height, encoding, step and data
(``rostopic pub /img sensor_msgs/Image '{encoding: bgr8}'`` is a 0 x 0 image; issue #26:
it ended both perception nodes). cv_bridge checks none of it consistently (Noetic's
Python ``imgmsg_to_cv2`` ignores ``step``), so the image-topic glue asks
:func:`image_message_problem` first and drops what it names. A CompressedImage's bytes are
checked the same way before OpenCV decodes them (:func:`compressed_image_problem`: a PNG of
a few bytes can declare a gigapixel image), and :func:`image_topic_type` says which of the
two types an image topic is read as.
"""

from typing import Optional, Tuple, Union

#: encoding -> (channels, bytes per channel) of the encodings cv_bridge converts to bgr8.
ENCODINGS = {
    'mono8': (1, 1), 'mono16': (1, 2),
    'bgr8': (3, 1), 'rgb8': (3, 1), 'bgra8': (4, 1), 'rgba8': (4, 1),
    'bgr16': (3, 2), 'rgb16': (3, 2), 'bgra16': (4, 2), 'rgba16': (4, 2),
    'bayer_rggb8': (1, 1), 'bayer_bggr8': (1, 1), 'bayer_gbrg8': (1, 1), 'bayer_grbg8': (1, 1),
    'yuv422': (2, 1),
}

#: The longest side accepted, in pixels (an 8K panorama fits).
MAX_SIDE_PX = 8192
#: The most pixels accepted (4096 x 4096; 4K UHD is 3840 x 2160).
MAX_PIXELS = 4096 * 4096


def image_message_problem(width: int, height: int, encoding: str, step: int, n_bytes: int) -> str:
    """Why an Image message with these fields cannot be used, or '' when it can.

    Args:
        width, height: the message's size in pixels.
        encoding: its ``encoding`` string.
        step: its row length in bytes.
        n_bytes: ``len(msg.data)``.

    Returns:
        '' or one phrase naming the problem ("width 0", "encoding '16UC1' is not one of
        ...", "step 10 is not width 4 x 3 bytes", ...).
    """
    if not (isinstance(width, int) and isinstance(height, int)) or width < 1 or height < 1:
        return 'size %rx%r: width and height must be at least 1' % (width, height)
    if width > MAX_SIDE_PX or height > MAX_SIDE_PX or width * height > MAX_PIXELS:
        return 'size %dx%d is larger than %d pixels a side or %d pixels in all' % (
            width, height, MAX_SIDE_PX, MAX_PIXELS)
    if encoding not in ENCODINGS:
        return 'encoding %r is not one of %s' % (encoding[:40] if isinstance(encoding, str) else encoding,
                                                 ', '.join(sorted(ENCODINGS)))
    channels, depth = ENCODINGS[encoding]
    row = width * channels * depth
    if step != row:
        # Noetic's cv_bridge reads rows as width x pixel bytes whatever the step says.
        return 'step %r is not width %d x %d bytes (%d)' % (step, width, channels * depth, row)
    if n_bytes != row * height:
        return '%d data bytes for %dx%d %s (%d expected)' % (n_bytes, width, height, encoding, row * height)
    return ''


# -- sensor_msgs/CompressedImage --

#: A compressed image is never larger than the largest raw image it may hold (bgr8).
MAX_COMPRESSED_BYTES = MAX_PIXELS * 3

_PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'
#: JPEG start-of-frame markers (baseline, progressive, lossless, arithmetic; not DHT C4,
#: JPG C8, DAC CC), whose segment holds the image's size.
_JPEG_SOF = frozenset(range(0xC0, 0xD0)) - {0xC4, 0xC8, 0xCC}


def compressed_codec(data: Union[bytes, bytearray]) -> str:
    """'jpeg', 'png' or '' for bytes that begin as neither."""
    if data[:3] == b'\xff\xd8\xff':
        return 'jpeg'
    if data[:8] == _PNG_SIGNATURE:
        return 'png'
    return ''


def compressed_size(data: Union[bytes, bytearray]) -> Optional[Tuple[int, int]]:
    """(width, height) a JPEG or PNG declares in its header, or None when it declares none.

    Read before decoding, so that a few bytes declaring a gigapixel image are refused
    before OpenCV allocates it.
    """
    codec = compressed_codec(data)
    if codec == 'png':
        if len(data) < 24 or data[12:16] != b'IHDR':
            return None
        return int.from_bytes(data[16:20], 'big'), int.from_bytes(data[20:24], 'big')
    if codec != 'jpeg':
        return None
    i = 2
    while i + 4 <= len(data):
        if data[i] != 0xFF:
            return None
        marker = data[i + 1]
        if marker == 0xFF:  # fill byte before a marker
            i += 1
            continue
        if marker == 0x01 or 0xD0 <= marker <= 0xD8:  # markers without a segment
            i += 2
            continue
        if marker == 0xDA:  # the scan starts: no frame header came first
            return None
        length = int.from_bytes(data[i + 2:i + 4], 'big')
        if marker in _JPEG_SOF:
            if i + 9 > len(data):
                return None
            return int.from_bytes(data[i + 7:i + 9], 'big'), int.from_bytes(data[i + 5:i + 7], 'big')
        if length < 2:
            return None
        i += 2 + length
    return None


def compressed_image_problem(fmt: str, data: Union[bytes, bytearray]) -> str:
    """Why a CompressedImage with this ``format`` and ``data`` cannot be used, or '' when it can.

    Used: a JPEG or PNG colour (or mono) image, as image_transport's ``compressed``
    plugin sends it (``format`` "bgr8; jpeg compressed bgr8", or plain "jpeg"/"png";
    an empty format is read from the bytes), within :data:`MAX_SIDE_PX` and
    :data:`MAX_PIXELS`. Refused: no data, more than :data:`MAX_COMPRESSED_BYTES`, a depth
    image (``compressedDepth``), a format naming another codec, bytes that are not the
    codec the format names, a header without a size or with a size out of bounds.

    Args:
        fmt: the message's ``format`` string.
        data: its ``data`` as bytes.

    Returns:
        '' or one phrase naming the problem.
    """
    if not isinstance(fmt, str):
        return 'format %r is not a string' % (fmt,)
    shown = fmt[:60]
    if not data:
        return 'no data'
    if len(data) > MAX_COMPRESSED_BYTES:
        return '%d bytes is more than %d' % (len(data), MAX_COMPRESSED_BYTES)
    words = fmt.lower()
    if 'compresseddepth' in words:
        return 'format %r is a depth image (compressedDepth), not a camera image' % shown
    named = 'jpeg' if ('jpeg' in words or 'jpg' in words) else 'png' if 'png' in words else ''
    if words.strip() and not named:
        return 'format %r names neither jpeg nor png' % shown
    codec = compressed_codec(data)
    if not codec:
        return 'data is neither a JPEG nor a PNG (format %r)' % shown
    if named and codec != named:
        return 'format %r says %s but the data is a %s' % (shown, named, codec.upper())
    size = compressed_size(data)
    if size is None:
        return '%s header declares no image size' % codec.upper()
    width, height = size
    if width < 1 or height < 1:
        return '%s declares size %dx%d' % (codec.upper(), width, height)
    if width > MAX_SIDE_PX or height > MAX_SIDE_PX or width * height > MAX_PIXELS:
        return '%s declares size %dx%d, larger than %d pixels a side or %d pixels in all' % (
            codec.upper(), width, height, MAX_SIDE_PX, MAX_PIXELS)
    return ''


#: ROS type names of the image topics the perception nodes read.
IMAGE_TYPE = 'sensor_msgs/Image'
COMPRESSED_TYPE = 'sensor_msgs/CompressedImage'


def image_topic_type(advertised: Optional[str], forced_compressed: bool = False) -> Optional[str]:
    """Which message type to subscribe an image topic with.

    Args:
        advertised: the topic's type as the master lists it, or None while nobody
            advertises it.
        forced_compressed: the source said ``compressed:NAME``.

    Returns:
        :data:`IMAGE_TYPE` or :data:`COMPRESSED_TYPE`, or None: not advertised yet (the
        caller subscribes as an Image meanwhile and looks again).

    Raises:
        ValueError: the topic is advertised with another type (naming it).
    """
    if forced_compressed:
        if advertised not in (None, COMPRESSED_TYPE):
            raise ValueError('is advertised as %s, not %s (give topic:NAME for a %s)'
                             % (advertised, COMPRESSED_TYPE, advertised))
        return COMPRESSED_TYPE
    if advertised in (None, IMAGE_TYPE, COMPRESSED_TYPE):
        return advertised
    raise ValueError('is advertised as %s; an image topic is %s or %s' % (advertised, IMAGE_TYPE, COMPRESSED_TYPE))
