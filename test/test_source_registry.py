"""The registry of sources: prefix -> opener, ROS openers registered from ros/, clear errors."""

import subprocess
import sys

import pytest

from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.params import ParameterError
from sk_tracking.perception import source_registry
from sk_tracking.perception.source_registry import (SourceOptions, SourceParameterError, open_source, register_source,
                                                    registered_sources)
from sk_tracking.perception.sources import SourceError


@pytest.fixture
def probe(monkeypatch):
    """A ``probe:`` opener that returns what it was given (the registry restored afterwards)."""
    monkeypatch.setattr(source_registry, '_OPENERS', dict(source_registry._OPENERS))
    register_source('probe:', lambda rest, options: (rest, options), 'a test opener')


def test_an_unknown_prefix_names_the_parameter_and_the_known_prefixes():
    with pytest.raises(SourceParameterError) as err:
        open_source('rtsp://camera.local/stream')
    text = str(err.value)
    assert text.startswith('parameter source: unknown prefix rtsp:'), text
    assert 'camera:' in text and 'performance:' in text
    # A node's build_or_exit takes it as a bad parameter (exit 2), the offline commands' cli as a
    # ConfigurationError (one line); one family only: not a SourceError (test_errors).
    assert isinstance(err.value, ParameterError) and isinstance(err.value, ConfigurationError)
    assert not isinstance(err.value, SourceError)


def test_a_prefix_with_nothing_after_it_names_the_parameter():
    with pytest.raises(SourceParameterError, match=r'^parameter source: performance: must be followed by a '
                                                   r'performance file'):
        open_source('performance:  ')


def test_the_opener_gets_the_rest_and_the_options(probe):
    rest, options = open_source(' probe: a:b ', realtime=True, loop=True, roi='1,2,3,4', rate_hz=5.0)
    assert rest == 'a:b'
    assert options == SourceOptions(realtime=True, loop=True, roi='1,2,3,4', rate_hz=5.0, video_time=False)


def test_video_time_reads_recorded_sources_unpaced(probe):
    _, options = open_source('probe:x', realtime=True, rate_hz=5.0, video_time=True)
    assert options.video_time and not options.realtime and options.rate_hz == 0.0


def test_an_existing_file_whose_name_looks_like_a_prefix_is_the_file(tmp_path, monkeypatch, probe):
    monkeypatch.chdir(tmp_path)
    (tmp_path / 'probe:clip.mp4').write_bytes(b'not a video')
    with pytest.raises(SourceError, match='video probe:clip.mp4'):
        open_source('probe:clip.mp4')  # the file (which is no video), not the probe: opener


def test_a_prefix_is_registered_once(probe):
    register_source('probe:', source_registry._OPENERS['probe:'].function, 'again')  # the same opener: fine
    with pytest.raises(ValueError, match='already registered'):
        register_source('probe:', lambda rest, options: None, 'another')
    for bad in ('probe', ':x', 'two words:', 7):
        with pytest.raises(ValueError, match='a name and a colon'):
            register_source(bad, lambda rest, options: None, 'bad')


def test_a_camera_in_video_time_is_refused_naming_video_time():
    for spec in ('0', 'camera:3', '/dev/video9'):
        with pytest.raises(ParameterError, match='^parameter video_time: camera'):
            open_source(spec, video_time=True)


@pytest.mark.system  # a Python of its own, so the registry starts empty of ROS openers
def test_the_library_alone_knows_no_ros_source_and_ros_registers_topic_and_bag():
    code = ('from sk_tracking.perception.source_registry import registered_sources as r\n'
            'print(sorted(o.prefix for o in r()))\n'
            'import sk_tracking.ros.source_openers\n'
            'print(sorted(o.prefix for o in r()))\n')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    alone, with_ros = out.stdout.splitlines()[-2:]
    assert alone == "['camera:', 'performance:']"
    assert with_ros == "['bag:', 'camera:', 'compressed:', 'performance:', 'topic:']"


def test_an_image_topic_in_video_time_is_refused_before_subscribing():
    pytest.importorskip('rospy')
    import sk_tracking.ros.source_openers  # noqa: F401  (registers topic: and bag:)
    for prefix in ('topic:', 'compressed:'):
        with pytest.raises(ParameterError, match='^parameter video_time: image topic image_raw runs in wall-clock'):
            open_source(prefix + 'image_raw', video_time=True)
    assert {'bag:', 'compressed:', 'topic:'} <= {o.prefix for o in registered_sources()}
