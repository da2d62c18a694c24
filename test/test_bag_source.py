"""The ``bag:FILE[:TOPIC]`` source on small bags written here: which topic, which errors,
recorded times, dropped messages, pacing and looping. (test_bag_replay.py drives the
video-time chain with it.)"""

import time

import numpy as np
import pytest

rosbag = pytest.importorskip('rosbag')
rospy = pytest.importorskip('rospy')

from nav_msgs.msg import Odometry  # noqa: E402
from sensor_msgs.msg import CompressedImage, Image  # noqa: E402

from sk_tracking.core.errors import ConfigurationError  # noqa: E402
from sk_tracking.data.bags import BagTopicError  # noqa: E402
from sk_tracking.msg import Holistic  # noqa: E402
from sk_tracking.perception.layout import Layout  # noqa: E402
from sk_tracking.perception.source_registry import open_source  # noqa: E402
from sk_tracking.perception.sources import SourceError  # noqa: E402
from sk_tracking.ros import source_openers  # noqa: E402,F401  (registers bag:)
from sk_tracking.ros.bag_source import BagHolisticSource, BagImageSource, split_bag_spec  # noqa: E402

POSE = Layout(('pose',))


@pytest.fixture(autouse=True)
def ros_time():
    """rospy's throttled logs read ROS time, which a node initialises (here: the wall clock)."""
    rospy.rostime.set_rostime_initialized(True)


def holistic(stamp_s, present=True, name=''):
    landmarks = {'pose': np.tile([0.5, 0.4, 0.0, 0.9], (33, 1)) + np.linspace(0, 0.1, 33)[:, None]} if present else {}
    h_key, flags = POSE.pack(landmarks)
    msg = Holistic(H_Key=h_key.tolist(), present=flags, parts=['pose'], width=64, height=48, Name=name)
    msg.header.stamp = rospy.Time.from_sec(stamp_s)
    msg.header.frame_id = 'camera'
    return msg


def image(stamp_s, value=0, width=8, height=6):
    msg = Image(width=width, height=height, encoding='bgr8', step=width * 3,
                data=bytes([value % 256]) * (width * height * 3))
    msg.header.stamp = rospy.Time.from_sec(stamp_s)
    msg.header.frame_id = 'cam'
    return msg


def write(path, messages):
    """messages: (topic, msg) in order; the receive time is the header stamp."""
    with rosbag.Bag(str(path), 'w') as bag:
        for topic, msg in messages:
            bag.write(topic, msg, msg.header.stamp if msg.header.stamp.to_sec() > 0 else rospy.Time(100))
    return str(path)


def odometry(stamp_s):
    msg = Odometry()
    msg.header.stamp = rospy.Time.from_sec(stamp_s)
    return msg


@pytest.fixture
def run_bag(tmp_path):
    """A video-time run's H_Topic: three start-up probes at 0.9 s, frames at 1.0-1.3 s, odom beside."""
    messages = [('/H_Topic', holistic(0.9, present=False)) for _ in range(3)]
    messages += [('/H_Topic', holistic(1.0 + 0.1 * k)) for k in range(4)]
    messages += [('/odom', odometry(1.0 + 0.1 * k)) for k in range(4)]
    return write(tmp_path / 'run.bag', messages)


def test_a_missing_bag_is_a_source_error_naming_it(tmp_path):
    path = str(tmp_path / 'none.bag')
    with pytest.raises(SourceError, match='none.bag: no such bag') as err:
        open_source('bag:' + path)
    assert not isinstance(err.value, ConfigurationError)  # a missing file, like a missing video: exit 1


def test_a_file_that_is_no_bag_is_refused_by_name(tmp_path):
    path = tmp_path / 'junk.bag'
    path.write_bytes(b'this is not a bag at all')
    with pytest.raises(SourceError, match='junk.bag: not a readable bag'):
        open_source('bag:%s' % path)


def test_a_missing_topic_names_the_parameter_and_lists_the_usable_ones(run_bag):
    with pytest.raises(BagTopicError) as err:
        open_source('bag:%s:/camera/image' % run_bag)
    text = str(err.value)
    assert text.startswith('parameter source: bag %s has no' % run_bag) and '/camera/image' in text, text
    assert '(it has: /H_Topic)' in text
    assert isinstance(err.value, ConfigurationError)  # a node: exit 2


def test_a_topic_of_another_type_is_refused_naming_its_type(run_bag):
    with pytest.raises(BagTopicError, match='topic /odom holds nav_msgs/Odometry, not sk_tracking/Holistic or '
                                            'sensor_msgs/Image or sensor_msgs/CompressedImage'):
        open_source('bag:%s:odom' % run_bag)


def test_a_bag_without_an_image_or_holistic_topic_says_what_it_has(tmp_path):
    path = write(tmp_path / 'odom.bag', [('/odom', odometry(1.0))])
    with pytest.raises(BagTopicError, match=r'has no .* topic \(it has: /odom\)'):
        open_source('bag:' + path)


def test_several_usable_topics_need_one_named(tmp_path):
    path = write(tmp_path / 'two.bag', [('/a/image', image(1.0)), ('/H_Topic', holistic(1.0))])
    with pytest.raises(BagTopicError, match=r'several .* topics \(/H_Topic, /a/image\): give one as bag:FILE:TOPIC'):
        open_source('bag:' + path)
    assert isinstance(open_source('bag:%s:/a/image' % path), BagImageSource)
    assert isinstance(open_source('bag:%s:H_Topic' % path), BagHolisticSource)  # relative spelling too


def test_a_holistic_bag_gives_the_recorded_messages_at_their_recorded_times(run_bag):
    source = open_source('bag:' + run_bag)  # the one Holistic topic, odom beside it
    assert isinstance(source, BagHolisticSource) and source.landmark_messages and source.recorded_clock
    frames = list(source)
    # The repeated probes count once (not later than the one before: left out), and that
    # leading "nobody" is where the replay's own probes go: not a frame.
    assert [round(f.source_time_s, 6) for f in frames] == [1.0, 1.1, 1.2, 1.3]
    assert source.skipped == 2 and source.n_frames == 4 and abs(source.fps - 10.0) < 1e-6
    assert source.start_s == pytest.approx(0.9) and source.first_stamp_s == pytest.approx(1.0)
    assert all(f.image is None and isinstance(f.message, Holistic) for f in frames)
    assert [f.index for f in frames] == list(range(4))
    assert list(frames[0].message.H_Key) == list(holistic(1.0).H_Key) and frames[0].frame_id == 'camera'
    assert source.layout.parts == ('pose',) and source.frame_size == (64, 48)


def test_a_bag_that_starts_and_ends_with_a_person_probes_and_closes_one_period_apart(tmp_path):
    path = write(tmp_path / 'p.bag', [('/H_Topic', holistic(2.0 + 0.05 * k)) for k in range(3)])
    source = open_source('bag:' + path)
    assert source.start_s == pytest.approx(1.95) and source.end_s == pytest.approx(2.15)
    assert len(list(source)) == 3


def test_a_last_nobody_is_the_recorded_runs_closing_message(tmp_path):
    messages = [('/H_Topic', holistic(1.0 + 0.1 * k)) for k in range(3)] + [('/H_Topic', holistic(1.3, False))]
    path = write(tmp_path / 'closed.bag', messages)
    source = open_source('bag:' + path)
    assert [round(f.source_time_s, 6) for f in source] == [1.0, 1.1, 1.2]
    assert source.end_s == pytest.approx(1.3) and source.n_frames == 3
    looping = open_source('bag:' + path, loop=True)  # a loop never closes: the nobody is a frame
    assert [round(next(iter(looping)).source_time_s, 6) for _ in range(5)] == [1.0, 1.1, 1.2, 1.3, 1.4]


def test_a_malformed_holistic_message_is_dropped(tmp_path):
    bad = holistic(1.1)
    bad.H_Key = bad.H_Key[:-4]  # one landmark short
    path = write(tmp_path / 'bad.bag', [('/H_Topic', holistic(1.0)), ('/H_Topic', bad), ('/H_Topic', holistic(1.2))])
    source = open_source('bag:' + path)
    assert [round(f.source_time_s, 6) for f in source] == [1.0, 1.2]
    assert source.dropped_messages == 1


def test_an_image_bag_gives_decoded_cropped_frames_and_drops_undecodable_ones(tmp_path):
    import cv2
    ok, png = cv2.imencode('.png', np.full((6, 8, 3), 200, np.uint8))
    compressed = CompressedImage(format='png', data=png.tobytes())
    compressed.header.stamp = rospy.Time.from_sec(2.2)
    broken = CompressedImage(format='jpeg', data=b'no jpeg')
    broken.header.stamp = rospy.Time.from_sec(2.3)
    path = write(tmp_path / 'img.bag', [('/cam', image(2.0, 10)), ('/cam', image(2.1, 20))])
    source = open_source('bag:' + path, roi='2,1,4,3')
    frames = list(source)
    assert source.frame_size == (4, 3) and not source.landmark_messages
    assert [f.image.shape for f in frames] == [(3, 4, 3)] * 2 and frames[1].image[0, 0, 0] == 20
    assert [round(f.source_time_s, 6) for f in frames] == [2.0, 2.1] and frames[0].frame_id == 'cam'
    path = write(tmp_path / 'compressed.bag', [('/c', compressed), ('/c', broken)])
    source = open_source('bag:' + path)
    frames = list(source)
    assert len(frames) == 1 and frames[0].image[0, 0, 0] == 200 and source.dropped_messages == 1


def test_a_bag_of_no_usable_image_does_not_open(tmp_path):
    broken = CompressedImage(format='jpeg', data=b'no jpeg')
    broken.header.stamp = rospy.Time.from_sec(1.0)
    with pytest.raises(SourceError, match='holds no usable message'):
        open_source('bag:' + write(tmp_path / 'b.bag', [('/c', broken)]))


def test_looping_goes_on_in_time_never_back(run_bag):
    source = open_source('bag:' + run_bag, loop=True)
    stamps = [next(iter(source)).source_time_s for _ in range(12)]
    assert all(b > a for a, b in zip(stamps, stamps[1:])), stamps
    # A pass lasts its span plus one period: the second pass starts at 0.9 + 0.5, with
    # the leading "nobody" (a frame like any other after the start).
    assert stamps[4] == pytest.approx(1.4) and stamps[5] == pytest.approx(1.5)


def test_real_time_plays_at_the_recorded_pace(tmp_path):
    path = write(tmp_path / 'paced.bag', [('/H_Topic', holistic(5.0 + 0.1 * k)) for k in range(6)])
    source = open_source('bag:' + path, realtime=True)
    assert source.live
    t0 = time.monotonic()
    assert len(list(source)) == 6
    assert time.monotonic() - t0 >= 0.5 - 0.02  # the last frame comes 0.5 s after the first
    unpaced = open_source('bag:' + path, realtime=True, video_time=True)  # video time: the lockstep paces
    t0 = time.monotonic()
    assert len(list(unpaced)) == 6 and not unpaced.live
    assert time.monotonic() - t0 < 0.5


def test_a_node_that_needs_images_refuses_a_bag_of_landmarks(run_bag):
    from sk_tracking.core.params import MISSING, ParameterError
    from sk_tracking.perception.publisher_config import publisher_config
    from sk_tracking.ros.source_openers import open_configured_source
    config = publisher_config(lambda name: {'source': 'bag:' + run_bag}.get(name, MISSING))
    with pytest.raises(ParameterError, match='^parameter source: bag .* holds landmark messages, not images'):
        open_configured_source(config, video_time=True, images_only=True)
    assert open_configured_source(config, video_time=True).landmark_messages  # the holistic publisher takes it


def test_a_file_named_like_file_colon_topic_is_the_file(tmp_path):
    odd = tmp_path / 'a:b.bag'
    odd.write_bytes(b'')
    assert split_bag_spec(str(odd)) == (str(odd), None)
    assert split_bag_spec('%s/x.bag:/cam' % tmp_path) == ('%s/x.bag' % tmp_path, '/cam')
