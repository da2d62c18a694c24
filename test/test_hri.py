"""REP 155 bodies without ROS (sk_tracking.people.hri): ids unique across runs, per-body
topic bookkeeping, the COCO-18 skeleton, pixel boxes; and the node's publishers
(sk_tracking.ros.hri_bodies) created and unregistered as the book says."""

import re
import types

import numpy as np
import pytest

from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.people.boxes import Box, PersonDetection
from sk_tracking.people.hri import (COCO18, NECK, BodyIds, BodyTopicBook, HriError, coco18, hri_config,
                                    pixel_roi)
from sk_tracking.people.tracker import PeopleTracker
from sk_tracking.perception.landmarks import Pose

ID = re.compile(r'^[a-z]{5}[1-9][0-9]*$')


def test_ids_are_five_letters_then_a_counter():
    ids = BodyIds()
    got = [ids() for _ in range(12)]
    assert all(ID.match(i) for i in got), got
    assert got == ['%s%d' % (ids.prefix, n) for n in range(1, 13)]


def test_two_runs_never_share_an_id():
    # Each run draws its own prefix from the OS's entropy: two runs (two allocators,
    # as two starts of the node) give disjoint ids.
    first, second = BodyIds(), BodyIds()
    assert first.prefix != second.prefix
    assert not {first() for _ in range(100)} & {second() for _ in range(100)}


def test_prefixes_are_not_a_fixed_sequence():
    assert len({BodyIds().prefix for _ in range(50)}) >= 49


@pytest.mark.parametrize('prefix', ['abc', 'ABCDE', 'abcd1', 'abcdef', ''])
def test_a_bad_prefix_is_refused(prefix):
    with pytest.raises(HriError, match='prefix'):
        BodyIds(prefix)


def test_the_tracker_takes_its_ids_from_the_allocator():
    ids = BodyIds('kqzra')
    tracker = PeopleTracker(max_people=3, new_id=ids)
    faces = [PersonDetection(Box(x, 100, 40, 40), None, 0.9) for x in (50, 300)]
    tracks = tracker.update(faces, 0.0)
    assert sorted(t.id for t in tracks) == ['kqzra1', 'kqzra2']


def test_a_body_gets_topics_when_it_appears_and_keeps_them_while_tracked():
    book = BodyTopicBook(forget_after_s=2.0, max_bodies=5)
    assert book.update(['a1'], 0.0) == (['a1'], [])
    for t in np.arange(0.1, 30.0, 0.1):
        assert book.update(['a1'], t) == ([], [])
    assert book.ids == ['a1']


def test_a_body_gone_a_while_loses_its_topics_and_not_before():
    book = BodyTopicBook(forget_after_s=2.0, max_bodies=5)
    book.update(['a1', 'a2'], 0.0)
    assert book.update(['a2'], 1.0) == ([], [])
    assert book.update(['a2'], 1.9) == ([], [])
    assert book.update(['a2'], 2.0) == ([], ['a1'])
    assert book.ids == ['a2']
    # Back within the timeout: the same topics, nothing created again.
    book.update([], 3.0)
    assert book.update(['a2'], 4.5) == ([], [])


def test_many_people_over_time_leak_no_topics():
    book = BodyTopicBook(forget_after_s=5.0, max_bodies=4)
    alive, created = set(), 0
    for n in range(2000):  # a new person every 0.1 s, each seen for 0.3 s
        t = n * 0.1
        tracked = ['p%d' % k for k in range(max(0, n - 2), n + 1)]
        change = book.update(tracked, t)
        created += len(change.added)
        alive |= set(change.added)
        alive -= set(change.removed)
        assert alive == set(book.ids)
        assert len(alive) <= 4
        assert set(tracked) <= alive, 'a body tracked now lost its topics'
    assert created == 2000


def test_past_the_bound_the_longest_gone_goes_first():
    book = BodyTopicBook(forget_after_s=100.0, max_bodies=2)
    book.update(['a'], 0.0)
    book.update(['b'], 1.0)
    assert book.update(['c'], 2.0) == (['c'], ['a'])
    assert book.ids == ['b', 'c']


def test_a_clock_that_goes_back_removes_nothing():
    book = BodyTopicBook(forget_after_s=2.0)
    book.update(['a'], 100.0)
    assert book.update([], 1.0) == ([], [])
    assert book.clear() == ['a'] and book.ids == []


@pytest.mark.parametrize('kwargs', [{'forget_after_s': 0}, {'forget_after_s': float('nan')}, {'max_bodies': 0},
                                    {'max_bodies': 2.5}])
def test_bad_book_settings_are_refused(kwargs):
    with pytest.raises(HriError):
        BodyTopicBook(**kwargs)


def test_coco18_takes_each_keypoint_from_its_mediapipe_landmark():
    pose = np.zeros((len(Pose), 4))
    pose[:, 0] = np.linspace(0.1, 0.9, len(Pose))
    pose[:, 1] = np.linspace(0.9, 0.1, len(Pose))
    pose[:, 3] = 0.8
    pose[Pose.LEFT_SHOULDER, 3] = 0.3
    points = coco18(pose)
    assert points.shape == (18, 3)
    # OpenPose COCO order: 4 = RIGHT_WRIST, 7 = LEFT_WRIST, 10 = RIGHT_ANKLE, 17 = RIGHT_EAR.
    for index, landmark in ((0, Pose.NOSE), (4, Pose.RIGHT_WRIST), (7, Pose.LEFT_WRIST),
                            (10, Pose.RIGHT_ANKLE), (14, Pose.LEFT_EYE), (17, Pose.RIGHT_EAR)):
        assert COCO18[index] == landmark
        assert points[index, :2] == pytest.approx(pose[landmark, :2])
    shoulders = pose[[Pose.LEFT_SHOULDER, Pose.RIGHT_SHOULDER], :2].mean(axis=0)
    assert points[NECK, :2] == pytest.approx(shoulders)
    assert points[NECK, 2] == pytest.approx(0.3), 'the neck is as sure as the less sure shoulder'


def test_coco18_stays_in_the_image_and_refuses_other_shapes():
    pose = np.full((len(Pose), 4), 1.7)
    pose[0] = [-0.2, np.nan, 0.0, -1.0]
    points = coco18(pose)
    assert points.min() >= 0.0 and points.max() <= 1.0
    with pytest.raises(ValueError, match='33'):
        coco18(np.zeros((21, 4)))


@pytest.mark.parametrize('box, roi', [
    (Box(10.4, 20.6, 30.0, 40.0), (10, 20, 31, 41)),
    (Box(-15, -5, 50, 50), (0, 0, 35, 45)),
    (Box(600, 450, 100, 100), (600, 450, 40, 30)),
    (Box(700, 500, 10, 10), (639, 479, 1, 1)),
])
def test_pixel_roi_is_whole_pixels_inside_the_image(box, roi):
    assert pixel_roi(box, 640, 480) == roi


def test_hri_parameters_and_their_defaults():
    config = hri_config(lambda name: MISSING)
    assert config == ('humans/bodies', 10.0, 20)
    values = {'bodies_ns': 'robot1/humans/bodies', 'body_topics_timeout_s': 3, 'max_body_topics': 5}
    assert hri_config(values.get) == ('robot1/humans/bodies', 3.0, 5)


@pytest.mark.parametrize('name, value', [('bodies_ns', 'bad ns!'), ('bodies_ns', ''), ('body_topics_timeout_s', 0),
                                         ('body_topics_timeout_s', float('inf')), ('max_body_topics', 0),
                                         ('max_body_topics', 1.5)])
def test_bad_hri_parameters_name_themselves(name, value):
    with pytest.raises(ParameterError, match=name):
        hri_config(lambda n: value if n == name else MISSING)


class FakePublisher:
    """Stands in for rospy.Publisher: this test isolates the node's bookkeeping, not ROS."""
    live = {}

    def __init__(self, topic, msg_type, queue_size):
        self.topic, self.sent = topic, []
        assert topic not in FakePublisher.live, 'two publishers on %s' % topic
        FakePublisher.live[topic] = self

    def publish(self, msg):
        self.sent.append(msg)

    def unregister(self):
        del FakePublisher.live[self.topic]


def person(body_id, x, visible=True):
    return types.SimpleNamespace(id=body_id, body=Box(x, 10, 100, 200), visible=visible)


def test_the_node_registers_and_unregisters_per_body_publishers(monkeypatch):
    from std_msgs.msg import Header

    from sk_tracking.people.hri import HriConfig
    from sk_tracking.ros import hri_bodies
    FakePublisher.live = {}
    monkeypatch.setattr(hri_bodies.rospy, 'Publisher', FakePublisher)
    bodies = hri_bodies.BodiesPublisher(HriConfig('humans/bodies', 2.0, 20))
    pose = np.full((len(Pose), 4), 0.5)
    frame = types.SimpleNamespace(people=[person('kqzra1', 0), person('kqzra2', 600)], poses={'kqzra2': pose})
    bodies.publish(frame, Header(), 640, 480, 0.0)
    assert sorted(FakePublisher.live) == ['humans/bodies/kqzra1/roi', 'humans/bodies/kqzra1/skeleton2d',
                                          'humans/bodies/kqzra2/roi', 'humans/bodies/kqzra2/skeleton2d',
                                          'humans/bodies/tracked']
    assert FakePublisher.live['humans/bodies/tracked'].sent[-1].ids == ['kqzra1', 'kqzra2']
    roi = FakePublisher.live['humans/bodies/kqzra2/roi'].sent[-1]
    assert (roi.x_offset, roi.y_offset, roi.width, roi.height) == (600, 10, 40, 200)
    assert not FakePublisher.live['humans/bodies/kqzra1/skeleton2d'].sent
    assert len(FakePublisher.live['humans/bodies/kqzra2/skeleton2d'].sent[-1].skeleton) == 18
    # kqzra1 leaves: listed no more at once, its publishers gone after the timeout.
    later = types.SimpleNamespace(people=[person('kqzra2', 600)], poses={})
    bodies.publish(later, Header(), 640, 480, 1.0)
    assert FakePublisher.live['humans/bodies/tracked'].sent[-1].ids == ['kqzra2']
    assert 'humans/bodies/kqzra1/roi' in FakePublisher.live
    bodies.publish(later, Header(), 640, 480, 2.5)
    assert sorted(FakePublisher.live) == ['humans/bodies/kqzra2/roi', 'humans/bodies/kqzra2/skeleton2d',
                                          'humans/bodies/tracked']
    assert bodies.body_ids == ['kqzra2']
    bodies.end(None, 'camera')
    assert sorted(FakePublisher.live) == ['humans/bodies/tracked']
    assert FakePublisher.live['humans/bodies/tracked'].sent[-1].ids == []
