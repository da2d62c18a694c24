"""The ``source`` parameter's value -> an open frame source, through one registry of prefixes.

A value is either ``PREFIX:REST``, opened by the opener registered for that prefix, or
a value without a registered prefix, opened as a plain path or camera index:

- an integer, or a string of digits: a camera index (``0``), unless a file of that
  name exists (a video called ``7`` is the video, not camera 7);
- ``/dev/videoN``: a camera device;
- a folder: its images in name order; an image file: that one image;
- any other file: a video.

Registered here: ``camera:N`` (camera index N, always) and ``performance:FILE`` (spans of
a video's frames, :mod:`sk_tracking.perception.performance`). Openers that need ROS
(``topic:NAME``, ``bag:FILE[:TOPIC]``) register from ``sk_tracking.ros.source_openers``,
so this module, and everything in the library, stays free of ROS.

An opener is ``opener(rest, options) -> source`` (rest: the value after the prefix;
options: :class:`SourceOptions`); it raises :class:`SourceError` when the source does not
open and a ConfigurationError (``SourceParameterError``, ``ParameterError``) when the
value or the mode cannot work (a camera in video time).
"""

import collections
import os
import re
from typing import Any, Callable, Dict, List

from sk_tracking.core.params import ParameterError
from sk_tracking.perception.image_folder_source import IMAGE_EXTENSIONS, ImageFolderSource
from sk_tracking.perception.performance import PerformanceSource
from sk_tracking.perception.sources import FrameSource, SourceError
from sk_tracking.perception.video_source import VideoCaptureSource

#: ``camera:N``: camera index N, even when a file called N exists.
CAMERA_PREFIX = 'camera:'

SourceOptions = collections.namedtuple('SourceOptions', ['realtime', 'loop', 'roi', 'rate_hz', 'video_time'],
                                       defaults=(False, False, None, 0.0, False))
SourceOptions.__doc__ = """How a source is to be read (the publisher's parameters of the same names).

Attributes:
    realtime: a recorded source is paced at its own rate (else read as fast as asked).
    loop: a recorded source starts again at its end.
    roi: (x, y, w, h) crop, or None.
    rate_hz: a folder's images per second (0: as fast as asked).
    video_time: the replay runs in video time: never paced (the lockstep sets the pace);
        a source on its own clock (camera, topic) is refused.
"""

#: What looks like a prefix: a letter, then letters, digits or ``+-._``, then ``:``.
PREFIX_PATTERN = re.compile(r'^([A-Za-z][A-Za-z0-9+._-]*:)')

Opener = collections.namedtuple('Opener', ['prefix', 'function', 'what'])
Opener.__doc__ = """A registered prefix: ``function(rest, options) -> source``, ``what`` it names."""

OpenerFunction = Callable[[str, SourceOptions], FrameSource]

_OPENERS: Dict[str, Opener] = {}


class SourceParameterError(ParameterError):
    """The ``source`` value cannot name a source (an unknown prefix, a prefix with nothing after it).

    A ParameterError: exit 2 for the nodes (build_or_exit), one line for the offline
    commands (sk_tracking.cli takes every ConfigurationError).
    """


def register_source(prefix: str, opener: OpenerFunction, what: str) -> None:
    """Registers ``opener`` for values starting with ``prefix``.

    Args:
        prefix: e.g. ``'bag:'`` (ends with a colon, matches :data:`PREFIX_PATTERN`).
        opener: callable (rest, options) -> source.
        what: a few words for the list of known prefixes ("a recorded bag").

    Raises:
        ValueError: a malformed prefix, or one already registered to another opener
            (registering the same opener again is a no-op).
    """
    match = PREFIX_PATTERN.match(prefix) if isinstance(prefix, str) else None
    if match is None or match.group(1) != prefix:
        raise ValueError('a source prefix is a name and a colon, got %r' % (prefix,))
    known = _OPENERS.get(prefix)
    if known is not None and known.function is not opener:
        raise ValueError('source prefix %s is already registered (%s)' % (prefix, known.what))
    _OPENERS[prefix] = Opener(prefix, opener, what)


def registered_sources() -> List[Opener]:
    """The registered :class:`Opener` s, by prefix."""
    return [_OPENERS[p] for p in sorted(_OPENERS)]


def describe_prefixes() -> str:
    """'bag: (a recorded bag), camera: (...)...' for messages and help."""
    return ', '.join('%s (%s)' % (o.prefix, o.what) for o in registered_sources())


def open_source(spec: Any, realtime: bool = False, loop: bool = False, roi: Any = None, rate_hz: float = 0.0,
                video_time: bool = False) -> FrameSource:
    """Opens the frame source that ``spec`` names (see the module docstring).

    Raises:
        SourceError: naming the source, if it does not exist or does not open.
        SourceParameterError: an unknown prefix (a ParameterError).
        ParameterError: the mode refuses the source (video time on a camera or a topic).
    """
    if isinstance(spec, bool):
        raise SourceParameterError('parameter source must be a camera index, a device, a path or PREFIX:..., '
                                   'got %r' % (spec,))
    options = SourceOptions(realtime=bool(realtime) and not video_time, loop=bool(loop), roi=roi,
                            rate_hz=0.0 if video_time else rate_hz, video_time=bool(video_time))
    text = str(spec).strip()
    match = PREFIX_PATTERN.match(text)
    if match and not os.path.exists(os.path.expanduser(text)):
        prefix = match.group(1)
        opener = _OPENERS.get(prefix)
        if opener is None:
            raise SourceParameterError('parameter source: unknown prefix %s in %r (known: %s; a path or a camera '
                                       'index has none)' % (prefix, text[:200], describe_prefixes()))
        rest = text[len(prefix):].strip()
        if not rest:
            raise SourceParameterError('parameter source: %s must be followed by %s' % (prefix, opener.what))
        return opener.function(rest, options)
    return open_path(text, options)


def refuse_in_video_time(options: SourceOptions, what: str) -> None:
    """Raises ParameterError naming video_time when ``options.video_time`` (``what`` runs on its own clock)."""
    if options.video_time:
        raise ParameterError('parameter video_time: %s runs in wall-clock time; video time needs a video, a '
                             'performance, an image folder or a bag (bag:FILE)' % what)


def is_camera_spec(spec: Any) -> bool:
    """True when ``spec`` names a camera (see :func:`open_source`), without opening anything."""
    if isinstance(spec, bool):
        return False
    text = str(spec).strip()
    return (text.startswith(CAMERA_PREFIX) or text.startswith('/dev/video')
            or (text.isdigit() and not os.path.isfile(text)))



def open_path(text: str, options: SourceOptions) -> FrameSource:
    """A value without a prefix: a camera index or device, a folder, an image or a video."""
    if is_camera_spec(text):
        refuse_in_video_time(options, 'camera %s' % text)
    # A file wins over a camera index of the same name: `7` is camera 7 only when no
    # file called 7 exists (camera:7 always means the camera).
    if text.isdigit() and not os.path.isfile(text):
        return VideoCaptureSource(int(text), roi=options.roi)
    path = os.path.expanduser(text)
    if not path:
        raise SourceError('source is empty: give a camera index, a device, a video, an image, a folder or '
                          'PREFIX:... (%s)' % describe_prefixes())
    if path.startswith('/dev/video'):
        return VideoCaptureSource(path, roi=options.roi)
    if os.path.isdir(path) or path.lower().endswith(IMAGE_EXTENSIONS):
        return ImageFolderSource(path, loop=options.loop, rate_hz=options.rate_hz, roi=options.roi)
    return VideoCaptureSource(path, realtime=options.realtime, loop=options.loop, roi=options.roi)


def _open_camera(rest: str, options: SourceOptions) -> FrameSource:
    if not rest.isdigit():
        raise SourceError('source %r: camera: must be followed by a camera index' % (CAMERA_PREFIX + rest))
    refuse_in_video_time(options, 'camera %s' % rest)
    return VideoCaptureSource(int(rest), roi=options.roi)


def _open_performance(rest: str, options: SourceOptions) -> FrameSource:
    return PerformanceSource(rest, realtime=options.realtime, loop=options.loop, roi=options.roi)


register_source(CAMERA_PREFIX, _open_camera, 'a camera index')
register_source('performance:', _open_performance, 'a performance file')
