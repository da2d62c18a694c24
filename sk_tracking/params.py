"""Parameter parsing for the nodes, without rospy.

A node hands in a ``lookup(name)`` callable that returns the value of ``~name`` if set,
else the original project's global ``/name``, else :data:`MISSING`; everything here is
then plain Python and unit-tested.
"""

import collections
import math

from sk_tracking.config_files import brief
from sk_tracking.layout import LayoutError, parse_parts
from sk_tracking.perception import SOLUTION_PARTS, SOLUTIONS
from sk_tracking.sources import SourceError, parse_roi

MISSING = object()


class ParameterError(ValueError):
    """A parameter has a value it cannot take. The message names the parameter."""


_TRUE = ('enable', 'enabled', 'true', 'yes', 'on', '1')
_FALSE = ('disable', 'disabled', 'false', 'no', 'off', '0')


def parse_enable(value, name):
    """Reads an on/off parameter: "enable"/"disable" as in the original launch file, or a bool.

    Raises:
        ParameterError: naming ``name`` for anything else.
    """
    if isinstance(value, bool):
        return value
    if isinstance(value, int) and value in (0, 1):
        return bool(value)
    if isinstance(value, str):
        v = value.strip().lower()
        if v in _TRUE:
            return True
        if v in _FALSE:
            return False
    raise ParameterError('parameter %s must be "enable", "disable", true or false; got %s' % (name, brief(value)))


def parse_float(value, name, minimum=None, maximum=None):
    """Reads a number within optional bounds, naming ``name`` when it is not one."""
    if isinstance(value, bool):
        raise ParameterError('parameter %s must be a number, got %r' % (name, value))
    try:
        number = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ParameterError('parameter %s must be a number, got %s' % (name, brief(value))) from None
    if number != number:
        raise ParameterError('parameter %s must be a number, got NaN' % name)
    if minimum is not None and number < minimum:
        raise ParameterError('parameter %s must be >= %g, got %g' % (name, minimum, number))
    if maximum is not None and number > maximum:
        raise ParameterError('parameter %s must be <= %g, got %g' % (name, maximum, number))
    return number


class Params:
    """Typed, validated reads of a node's parameters through a ``lookup`` callable.

    Every read takes the parameter's default and raises :class:`ParameterError` naming
    the parameter when the value does not fit. Config builders of every node use it, so
    the checks and their messages are the same everywhere.

    Args:
        lookup: callable name -> value or :data:`MISSING`.
    """

    def __init__(self, lookup):
        self._lookup = lookup

    def raw(self, name, default):
        """The value as given, or ``default`` when the parameter is not set."""
        value = self._lookup(name)
        return default if value is MISSING else value

    def number(self, name, default, minimum=None, maximum=None):
        """A float within the optional bounds."""
        return parse_float(self.raw(name, default), name, minimum, maximum)

    def positive(self, name, default, maximum=None):
        """A float > 0 (and <= ``maximum``)."""
        value = self.number(name, default, 0.0, maximum)
        if value <= 0:
            raise ParameterError('parameter %s must be > 0, got %g' % (name, value))
        return value

    def integer(self, name, default, minimum=None, maximum=None):
        """A whole number (2 or 2.0, not 2.5, true, NaN or infinity) in [minimum, maximum]."""
        value = self.raw(name, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                or value != int(value):
            raise ParameterError('parameter %s must be a whole number, got %s' % (name, brief(value)))
        if minimum is not None and value < minimum:
            raise ParameterError('parameter %s must be a whole number >= %d, got %r' % (name, minimum, value))
        if maximum is not None and value > maximum:
            raise ParameterError('parameter %s must be a whole number <= %d, got %r' % (name, maximum, value))
        return int(value)

    def flag(self, name, default):
        """An on/off value (see :func:`parse_enable`)."""
        return parse_enable(self.raw(name, default), name)

    def text(self, name, default='', choices=None):
        """A string, stripped, optionally one of ``choices``."""
        value = self.raw(name, default)
        if not isinstance(value, str):
            raise ParameterError('parameter %s must be a string, got %s' % (name, brief(value)))
        value = value.strip()
        if choices is not None and value not in choices:
            raise ParameterError('parameter %s must be one of %s, got %s' % (name, ', '.join(choices), brief(value)))
        return value


PublisherConfig = collections.namedtuple('PublisherConfig', [
    'source', 'solution', 'parts', 'topic', 'image_topic', 'rate_hz', 'realtime', 'loop',
    'roi', 'display', 'mirrored', 'static_image_mode', 'min_detection_confidence',
    'min_tracking_confidence', 'frame_timeout_s', 'name', 'frame_id'])


def publisher_config(lookup):
    """Builds the holistic publisher's configuration from its parameters.

    The original project's parameters keep their names and values: ``webcam`` (camera
    index, used when ``source`` is not set), ``enable_right_hand``, ``enable_left_hand``,
    ``enable_pose``, ``enable_face_mesh``. ``parts`` (a comma list) overrides the four
    enables when given.

    Args:
        lookup: callable name -> value or MISSING (private first, then global).

    Raises:
        ParameterError: naming the first parameter with a bad value.
    """
    get = Params(lookup).raw

    solution = str(get('solution', 'holistic'))
    if solution not in SOLUTIONS:
        raise ParameterError('parameter solution must be one of %s, got %s' % (', '.join(SOLUTIONS), brief(solution)))

    parts_value = get('parts', '')
    if parts_value not in ('', None, []):
        try:
            parts = parse_parts(parts_value)
        except LayoutError as exc:
            raise ParameterError('parameter parts: %s' % exc) from None
    else:
        enables = (('right_hand', 'enable_right_hand', 'enable'),
                   ('left_hand', 'enable_left_hand', 'enable'),
                   ('pose', 'enable_pose', 'enable'),
                   ('face', 'enable_face_mesh', 'disable'))
        parts = tuple(part for part, param, default in enables
                      if parse_enable(get(param, default), param))
        # With the hands or pose solution, parts it cannot give are simply not asked for.
        parts = tuple(p for p in parts if p in SOLUTION_PARTS[solution])
        if not parts:
            raise ParameterError('parameters enable_*: every part the %s solution gives is disabled' % solution)
    unsupported = [p for p in parts if p not in SOLUTION_PARTS[solution]]
    if unsupported:
        raise ParameterError('parameter parts: solution %s cannot provide %s'
                             % (solution, ', '.join(unsupported)))

    source = get('source', '')
    if source in ('', None):
        webcam = get('webcam', 0)
        try:
            source = int(webcam)
        except (TypeError, ValueError):
            source = str(webcam)  # a device path such as /dev/video2
    try:
        roi = parse_roi(get('roi', ''))
    except SourceError as exc:
        raise ParameterError('parameter roi: %s' % exc) from None

    topic = str(get('topic', 'H_Topic'))
    if not topic:
        raise ParameterError('parameter topic must not be empty')
    return PublisherConfig(
        source=source,
        solution=solution,
        parts=parts,
        topic=topic,
        image_topic=str(get('image_topic', 'annotated_image')),
        rate_hz=parse_float(get('rate_hz', 0.0), 'rate_hz', minimum=0.0),
        realtime=parse_enable(get('realtime', True), 'realtime'),
        loop=parse_enable(get('loop', False), 'loop'),
        roi=roi,
        display=parse_enable(get('display', False), 'display'),
        mirrored=parse_enable(get('mirrored', False), 'mirrored'),
        static_image_mode=parse_enable(get('static_image_mode', False), 'static_image_mode'),
        min_detection_confidence=parse_float(get('min_detection_confidence', 0.5),
                                             'min_detection_confidence', 0.0, 1.0),
        min_tracking_confidence=parse_float(get('min_tracking_confidence', 0.5),
                                            'min_tracking_confidence', 0.0, 1.0),
        frame_timeout_s=parse_float(get('frame_timeout_s', 2.0), 'frame_timeout_s', minimum=0.1),
        name=str(get('name', '')),
        frame_id=str(get('frame_id', 'camera')),
    )
