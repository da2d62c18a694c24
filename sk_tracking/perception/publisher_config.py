"""The perception node's parameters: source, solution, parts and MediaPipe settings."""

import collections

from sk_tracking.core.declarations import Declaration, Lookup, Parameter, Values
from sk_tracking.core.params import ParameterError
from sk_tracking.perception.landmark_detector import SOLUTION_PARTS, SOLUTIONS
from sk_tracking.perception.layout import LayoutError, parse_parts
from sk_tracking.perception.sources import SourceError, parse_roi
from sk_tracking.perception.worker_pool import MAX_WORKERS, MIN_WORKERS

PublisherConfig = collections.namedtuple('PublisherConfig', [
    'source', 'solution', 'parts', 'topic', 'image_topic', 'rate_hz', 'realtime', 'loop',
    'roi', 'display', 'mirrored', 'static_image_mode', 'min_detection_confidence',
    'min_tracking_confidence', 'frame_timeout_s', 'name', 'frame_id', 'workers'], defaults=(1,))

#: The slowest paced rate, Hz (0 is "unpaced"): a frame every 100 s. A rate of 1e-300 Hz
#: waited 1e300 s per frame, which time.sleep cannot even take (OverflowError).
MIN_RATE_HZ = 0.01
#: What ``source`` starts with to name a sensor_msgs/Image topic (``topic:NAME``).
TOPIC_PREFIX = 'topic:'
#: What ``source`` starts with to name a sensor_msgs/CompressedImage topic, whatever type the
#: master lists for it (``compressed:NAME``; ``topic:NAME`` reads either type, as listed).
COMPRESSED_PREFIX = 'compressed:'


def _rate_problem(rate_hz: float) -> str:
    return '' if rate_hz == 0 or rate_hz >= MIN_RATE_HZ else \
        'must be 0 (unpaced) or >= %g, got %g' % (MIN_RATE_HZ, rate_hz)


#: The perception node's own parameters: the source, the solution and parts, MediaPipe's
#: settings. The original project's names keep their values (``original``: also read as
#: the global ``/name``, as its launch file set them).
PUBLISHER_PARAMETERS = Declaration('publisher', [
    Parameter('webcam', 'value', 0, 'camera index or /dev/videoN, used when source is empty', original=True),
    Parameter('enable_right_hand', 'flag', 'enable', 'the right hand\'s 21 landmarks', original=True),
    Parameter('enable_left_hand', 'flag', 'enable', 'the left hand\'s 21 landmarks', original=True),
    Parameter('enable_pose', 'flag', 'enable', 'the 33 pose landmarks', original=True),
    Parameter('enable_face_mesh', 'flag', 'disable', 'the 468 face landmarks (holistic only)', original=True),
    Parameter('source', 'value', '',
              'camera index, /dev/videoN, video, image or folder, performance:FILE, topic:NAME, compressed:NAME, '
              'bag:FILE[:TOPIC]'),
    Parameter('solution', 'text', 'holistic', 'the MediaPipe solution', choices=SOLUTIONS),
    Parameter('parts', 'value', '', 'comma list overriding the enable_* parameters (pose,left_hand)'),
    Parameter('topic', 'topic', 'H_Topic', 'landmarks out'),
    Parameter('image_topic', 'topic', 'annotated_image',
              'landmarks drawn on the frame (and JPEG on <image_topic>/compressed), while subscribed'),
    Parameter('rate_hz', 'number', 0.0, 'upper bound on frames per second (0: none)', minimum=0.0, unit='Hz',
              check=_rate_problem),
    Parameter('realtime', 'flag', True, 'video files at their own frame rate; false: as fast as possible'),
    Parameter('loop', 'flag', False, 'videos and folders start again at the end'),
    Parameter('roi', 'value', '', 'crop x,y,w,h (pixels) before MediaPipe'),
    Parameter('display', 'flag', False, 'an OpenCV window'),
    Parameter('mirrored', 'flag', False, 'the input is a mirrored selfie view'),
    Parameter('static_image_mode', 'flag', False, 'true for unrelated photos'),
    Parameter('min_detection_confidence', 'number', 0.5, "MediaPipe's detection threshold",
              minimum=0.0, maximum=1.0),
    Parameter('min_tracking_confidence', 'number', 0.5, "MediaPipe's tracking threshold", minimum=0.0, maximum=1.0),
    Parameter('frame_timeout_s', 'number', 2.0, 'a live source silent this long: warn and publish "nobody"',
              minimum=0.1, unit='s'),
    Parameter('name', 'value', '', 'a class label put in every message'),
    Parameter('frame_id', 'frame_id', 'camera', "the frame of every message (an image topic's own wins)"),
    # MediaPipe processes (sk_tracking.perception.worker_pool); a launch file's choice,
    # never the machine's core count, so a replay takes the same path everywhere.
    Parameter('workers', 'integer', 1, 'MediaPipe worker processes', minimum=MIN_WORKERS, maximum=MAX_WORKERS),
])

#: The original project's parameters that its launch file set globally (``/webcam``, ...);
#: the perception nodes read them as ``~name``, else ``/name``; every other parameter is
#: private only.
GLOBAL_PARAMETERS = PUBLISHER_PARAMETERS.global_names()


def publisher_config(lookup: Lookup, parameters: Declaration = PUBLISHER_PARAMETERS) -> PublisherConfig:
    """Builds the holistic publisher's configuration from its parameters
    (:data:`PUBLISHER_PARAMETERS`).

    ``parts`` (a comma list) overrides the four enables when given.

    Args:
        lookup: callable name -> value or MISSING (private; the nodes fall back to the
            global ``/name`` for :data:`GLOBAL_PARAMETERS` only).
        parameters: the declaration to read, :data:`PUBLISHER_PARAMETERS` or a part of it
            (``PUBLISHER_PARAMETERS.without(...)``: a parameter left out is not read and
            takes its declared default).

    Raises:
        ParameterError: naming the first parameter with a bad value.
    """
    read = dict(parameters.read(lookup))
    v = Values({p.name: read.get(p.name, p.default) for p in PUBLISHER_PARAMETERS.parameters})
    solution = v.solution
    if v.parts not in ('', None, []):
        try:
            parts = parse_parts(v.parts)
        except LayoutError as exc:
            raise ParameterError('parameter parts: %s' % exc) from None
    else:
        enables = (('right_hand', 'enable_right_hand'), ('left_hand', 'enable_left_hand'),
                   ('pose', 'enable_pose'), ('face', 'enable_face_mesh'))
        parts = tuple(part for part, param in enables if v[param])
        # With the hands or pose solution, parts it cannot give are simply not asked for.
        parts = tuple(p for p in parts if p in SOLUTION_PARTS[solution])
        if not parts:
            raise ParameterError('parameters enable_*: every part the %s solution gives is disabled' % solution)
    unsupported = [p for p in parts if p not in SOLUTION_PARTS[solution]]
    if unsupported:
        raise ParameterError('parameter parts: solution %s cannot provide %s'
                             % (solution, ', '.join(unsupported)))

    source = v.source
    if source in ('', None):
        try:
            source = int(v.webcam)
        except (TypeError, ValueError):
            source = str(v.webcam)  # a device path such as /dev/video2
    for prefix in (TOPIC_PREFIX, COMPRESSED_PREFIX):
        if isinstance(source, str) and source.strip().startswith(prefix) and not source.strip()[len(prefix):].strip():
            raise ParameterError('parameter source: %s must be followed by an image topic name (%simage_raw)'
                                 % (prefix, prefix))
    try:
        roi = parse_roi(v.roi)
    except SourceError as exc:
        raise ParameterError('parameter roi: %s' % exc) from None
    return PublisherConfig(
        source=source, solution=solution, parts=parts, topic=v.topic, image_topic=v.image_topic,
        rate_hz=v.rate_hz, realtime=v.realtime, loop=v.loop, roi=roi, display=v.display, mirrored=v.mirrored,
        static_image_mode=v.static_image_mode, min_detection_confidence=v.min_detection_confidence,
        min_tracking_confidence=v.min_tracking_confidence, frame_timeout_s=v.frame_timeout_s, name=str(v.name),
        frame_id=v.frame_id, workers=v.workers)
