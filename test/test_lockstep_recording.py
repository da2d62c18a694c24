"""The pieces of the recorder inside the video-time lockstep (``bag_recorder.py --video-time``):
what it acknowledges (video_time.RecordingAck), which messages carry a stamp
(video_time.starts_with_header) and the bag it writes (data.bags.BagWriter). The
recorder end to end, in a real chain, is test_bag_replay.py's (make test).
"""

import io
import os

import pytest

from sk_tracking.data.bags import BagError, BagWriter, open_bag
from sk_tracking.perception.video_time import RecordingAck, header_stamp_s, starts_with_header

rosbag = pytest.importorskip('rosbag')
genpy = pytest.importorskip('genpy')


def test_nothing_is_acknowledged_until_every_topic_is_in_the_bag():
    ack = RecordingAck(['/H_Topic', '/odom'])
    assert ack.recorded('/H_Topic', 0.9) is None  # odom not connected yet: frame 0 must wait
    assert ack.recorded('/H_Topic', 0.9) is None
    assert ack.recorded('/odom', 0.9) == 0.9


def test_the_acknowledged_time_is_the_oldest_topics_and_only_moves_forward():
    ack = RecordingAck(['/H_Topic', '/odom'])
    ack.recorded('/odom', 1.0)
    assert ack.recorded('/H_Topic', 1.0) == 1.0
    assert ack.recorded('/odom', 1.1) is None  # H_Topic of 1.1 is not written yet
    assert ack.recorded('/H_Topic', 1.2) == 1.1
    assert ack.recorded('/H_Topic', 0.5) is None  # an older message moves nothing back
    assert ack.recorded('/odom', 1.3) == 1.2
    assert ack.acknowledged_s == 1.2


def test_a_topic_without_stamps_is_recorded_but_not_waited_for():
    ack = RecordingAck(['/H_Topic', '/chatter'])
    assert ack.recorded('/H_Topic', 1.0) is None
    ack.unstamped('/chatter')
    assert ack.recorded('/H_Topic', 1.1) == 1.1
    assert ack.recorded('/chatter', 5.0) is None


def test_messages_that_start_with_a_header_are_told_from_the_rest():
    from nav_msgs.msg import Odometry
    from std_msgs.msg import Header, String

    from sk_tracking.msg import Holistic
    assert starts_with_header(Odometry._full_text) and starts_with_header(Holistic._full_text)
    assert starts_with_header(Header._full_text, Header._type)  # an acknowledgement topic itself
    assert not starts_with_header(Header._full_text) and not starts_with_header(String._full_text, String._type)
    assert not starts_with_header('# only a comment\n\n')
    assert starts_with_header('# a comment first\n  std_msgs/Header header  # the stamp\nint32 x\n')


def serialized(msg):
    buffer = io.BytesIO()
    msg.serialize(buffer)
    return buffer.getvalue()


def connection_of(cls):
    return {'type': cls._type, 'md5sum': cls._md5sum, 'message_definition': cls._full_text,
            'callerid': '/mediapipe', 'latching': '0'}


def test_the_writer_keeps_messages_as_received_and_renames_the_bag_when_closed(tmp_path):
    from nav_msgs.msg import Odometry

    from sk_tracking.msg import Holistic
    writer = BagWriter(str(tmp_path / 'run'), now=0.0)
    assert writer.active_path == writer.path + '.active' and os.path.exists(writer.active_path)
    sent = []
    for k in range(3):
        odom = Odometry()
        odom.header.stamp = genpy.Time.from_sec(1.0 + k / 10)
        odom.pose.pose.position.x = 0.1 * k
        landmarks = Holistic(H_Key=[0.5] * 4, parts=['pose'], present=[True], width=640, height=480)
        landmarks.header.stamp = odom.header.stamp
        for topic, msg in (('/odom', odom), ('/H_Topic', landmarks)):
            data = serialized(msg)
            assert header_stamp_s(data) == pytest.approx(1.0 + k / 10)
            writer.write(topic, data, 1.0 + k / 10, connection_of(type(msg)))
            sent.append((topic, msg))
    path = writer.close()
    assert path == writer.path and path.endswith('.bag') and not os.path.exists(writer.active_path)
    assert writer.close() == path  # once closed, closing again does nothing
    with open_bag(path) as bag:
        got = [(topic, msg) for topic, msg, _ in bag.read_messages()]
        info = bag.get_type_and_topic_info().topics
    assert info['/H_Topic'].msg_type == 'sk_tracking/Holistic' and info['/odom'].msg_type == 'nav_msgs/Odometry'
    assert [t for t, _ in got] == [t for t, _ in sent]
    assert [serialized(m) for _, m in got] == [serialized(m) for _, m in sent]
    assert writer.messages == 6


def test_the_writer_never_overwrites_a_bag(tmp_path):
    first = BagWriter(str(tmp_path / 'run'), now=0.0)
    first.close()
    with pytest.raises(BagError, match='exists already'):
        BagWriter(str(tmp_path / 'run'), now=0.0)


def test_a_bag_that_cannot_be_created_is_a_bag_error_naming_it(tmp_path):
    with pytest.raises(BagError, match='cannot create the bag'):
        BagWriter(str(tmp_path / 'no_such_folder' / 'run'), now=0.0)
