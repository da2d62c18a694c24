"""Video time: the frame -> stamp mapping, acknowledgements, header stamps, parameters."""

import io
import threading
import time

import pytest
import rospy
from geometry_msgs.msg import TwistStamped
from nav_msgs.msg import Odometry
from std_msgs.msg import Header

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.msg import Gesture
from sk_tracking.perception.video_time import AckTracker, VideoClock, header_stamp_s, video_time_config


def serialized(msg):
    buffer = io.BytesIO()
    msg.serialize(buffer)
    return buffer.getvalue()


@pytest.mark.parametrize('cls', [Header, Gesture, Odometry, TwistStamped])
def test_header_stamp_is_read_from_any_message_that_starts_with_a_header(cls):
    msg = cls()
    header = msg if cls is Header else msg.header
    header.stamp = rospy.Time(12, 345000000)
    header.frame_id = 'camera'
    assert header_stamp_s(serialized(msg)) == pytest.approx(12.345)


def test_a_buffer_too_short_for_a_header_is_an_error():
    with pytest.raises(ValueError, match='too short'):
        header_stamp_s(b'\x00' * 5)


def test_video_clock_counts_frames_forward():
    clock = VideoClock(30.0, start_s=1.0)
    assert clock.stamp_s(0) == 1.0
    assert clock.stamp_s(30) == pytest.approx(2.0)
    assert clock.stamp_s(-1) < 1.0  # the start-up probes come before the first frame
    with pytest.raises(ValueError):
        VideoClock(0)


def test_wait_returns_once_every_topic_acknowledged():
    tracker = AckTracker(['a', 'b'])
    tracker.ack('a', 1.0)
    assert tracker.lagging(1.0) == ['b']

    def later():
        time.sleep(0.05)
        tracker.ack('b', 1.0)
    threading.Thread(target=later).start()
    assert tracker.wait(1.0, timeout_s=30.0) == []
    assert not tracker.timeouts


def test_an_older_acknowledgement_does_not_count():
    tracker = AckTracker(['a'])
    tracker.ack('a', 2.0)
    tracker.ack('a', 1.0)  # late and out of order: the newest stays
    assert tracker.latest('a') == 2.0
    assert tracker.wait(2.0, timeout_s=0.01) == []
    assert tracker.wait(3.0, timeout_s=0.01) == ['a']


def test_a_topic_that_times_out_is_no_longer_waited_for():
    clock = [0.0]
    tracker = AckTracker(['dead', 'alive'], clock=lambda: clock[0])
    tracker.ack('alive', 5.0)

    class Advance:  # each poll of should_stop moves the fake clock on
        def __call__(self):
            clock[0] += 1.0
            return False
    assert tracker.wait(5.0, timeout_s=3.0, should_stop=Advance()) == ['dead']
    assert tracker.timeouts['dead'] == 1
    # Dropped: the next frame does not wait for it again.
    t0 = clock[0]
    assert tracker.wait(6.0, timeout_s=3.0, should_stop=Advance()) == ['alive']
    assert tracker.dropped == {'dead', 'alive'}
    assert clock[0] - t0 >= 3.0


def test_wait_without_dropping_keeps_the_topic():
    tracker = AckTracker(['a'])
    assert tracker.wait(1.0, timeout_s=0.01, drop_on_timeout=False) == ['a']
    assert not tracker.dropped
    tracker.ack('a', 1.0)
    assert tracker.wait(1.0, timeout_s=0.01) == []


def test_should_stop_ends_a_wait():
    tracker = AckTracker(['a'])
    t0 = time.monotonic()
    assert tracker.wait(1.0, timeout_s=30.0, should_stop=lambda: True) == ['a']
    assert time.monotonic() - t0 < 5.0


def lookup_from(values):
    return lambda name: values.get(name, MISSING)


def test_video_time_parameters():
    config = video_time_config(lookup_from({}))
    assert not config.enabled and config.sync_topics == () and config.sync_timeout_s == 10.0
    config = video_time_config(lookup_from({'video_time': True, 'sync_topics': '/a, /b',
                                            'clock_sync_topics': ['odom'], 'sync_timeout_s': 2}))
    assert config.enabled and config.sync_topics == ('/a', '/b') and config.clock_sync_topics == ('odom',)


@pytest.mark.parametrize('values, name', [
    ({'video_time': 'perhaps'}, 'video_time'),
    ({'video_time': True, 'sync_timeout_s': 0}, 'sync_timeout_s'),
    ({'video_time': True, 'sync_timeout_s': float('inf')}, 'sync_timeout_s'),
    ({'video_time': True, 'sync_timeout_s': float('nan')}, 'sync_timeout_s'),
    ({'video_time': True, 'sync_topics': [1, 2]}, 'sync_topics'),
    ({'sync_topics': '/a'}, 'sync_topics'),
    ({'video_time': True, 'clock_start_s': -1}, 'clock_start_s'),
])
def test_bad_video_time_parameters_name_themselves(values, name):
    with pytest.raises(ParameterError, match=name):
        video_time_config(lookup_from(values))
