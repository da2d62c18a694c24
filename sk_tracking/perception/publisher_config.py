"""The perception node's parameters: source, solution, parts and MediaPipe settings."""

import collections

from sk_tracking.core.config_files import brief
from sk_tracking.core.params import ParameterError, Params, parse_enable, parse_float, parse_frame_id, parse_topic
from sk_tracking.perception.landmark_detector import SOLUTION_PARTS, SOLUTIONS
from sk_tracking.perception.layout import LayoutError, parse_parts
from sk_tracking.perception.sources import SourceError, parse_roi
from sk_tracking.perception.worker_pool import MAX_WORKERS, MIN_WORKERS

PublisherConfig = collections.namedtuple('PublisherConfig', [
    'source', 'solution', 'parts', 'topic', 'image_topic', 'rate_hz', 'realtime', 'loop',
    'roi', 'display', 'mirrored', 'static_image_mode', 'min_detection_confidence',
    'min_tracking_confidence', 'frame_timeout_s', 'name', 'frame_id', 'workers'], defaults=(1,))

#: The original project's parameters that its launch file set globally (``/webcam``, ...);
#: the perception nodes read them as ``~name``, else ``/name``; every other parameter is
#: private only.
GLOBAL_PARAMETERS = ('webcam', 'enable_right_hand', 'enable_left_hand', 'enable_pose', 'enable_face_mesh')

#: The slowest paced rate, Hz (0 is "unpaced"): a frame every 100 s. A rate of 1e-300 Hz
#: waited 1e300 s per frame, which time.sleep cannot even take (OverflowError).
MIN_RATE_HZ = 0.01
#: What ``source`` starts with to name a sensor_msgs/Image topic (``topic:NAME``).
TOPIC_PREFIX = 'topic:'
#: What ``source`` starts with to name a sensor_msgs/CompressedImage topic, whatever type the
#: master lists for it (``compressed:NAME``; ``topic:NAME`` reads either type, as listed).
COMPRESSED_PREFIX = 'compressed:'


def publisher_config(lookup):
    """Builds the holistic publisher's configuration from its parameters.

    The original project's parameters keep their names and values: ``webcam`` (camera
    index, used when ``source`` is not set), ``enable_right_hand``, ``enable_left_hand``,
    ``enable_pose``, ``enable_face_mesh``. ``parts`` (a comma list) overrides the four
    enables when given.

    Args:
        lookup: callable name -> value or MISSING (private; the nodes fall back to the
            global ``/name`` for :data:`GLOBAL_PARAMETERS` only).

    Raises:
        ParameterError: naming the first parameter with a bad value.
    """
    params = Params(lookup)
    get = params.raw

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
    for prefix in (TOPIC_PREFIX, COMPRESSED_PREFIX):
        if isinstance(source, str) and source.strip().startswith(prefix) and not source.strip()[len(prefix):].strip():
            raise ParameterError('parameter source: %s must be followed by an image topic name (%simage_raw)'
                                 % (prefix, prefix))
    rate_hz = parse_float(get('rate_hz', 0.0), 'rate_hz', minimum=0.0)
    if 0 < rate_hz < MIN_RATE_HZ:
        raise ParameterError('parameter rate_hz must be 0 (unpaced) or >= %g, got %g' % (MIN_RATE_HZ, rate_hz))
    try:
        roi = parse_roi(get('roi', ''))
    except SourceError as exc:
        raise ParameterError('parameter roi: %s' % exc) from None

    topic = parse_topic(get('topic', 'H_Topic'), 'topic')
    return PublisherConfig(
        source=source,
        solution=solution,
        parts=parts,
        topic=topic,
        image_topic=parse_topic(get('image_topic', 'annotated_image'), 'image_topic'),
        rate_hz=rate_hz,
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
        frame_id=parse_frame_id(get('frame_id', 'camera'), 'frame_id'),
        # MediaPipe processes (sk_tracking.perception.worker_pool); a launch file's choice,
        # never the machine's core count, so a replay takes the same path everywhere.
        workers=params.integer('workers', 1, MIN_WORKERS, MAX_WORKERS),
    )
