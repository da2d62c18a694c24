"""Whether a sensor_msgs/Image's fields describe an image the perception nodes can use, without ROS.

A hostile or broken publisher can send any width, height, encoding, step and data
(``rostopic pub /img sensor_msgs/Image '{encoding: bgr8}'`` is a 0 x 0 image; issue #26:
it ended both perception nodes). cv_bridge checks none of it consistently (Noetic's
Python ``imgmsg_to_cv2`` ignores ``step``), so the image-topic glue asks
:func:`image_message_problem` first and drops what it names.
"""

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


def image_message_problem(width, height, encoding, step, n_bytes):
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
