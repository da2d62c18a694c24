"""People tracking (sk_tracking.people.finder): stable ids, timeouts, the body region."""

import pytest

from sk_tracking.people.finder import Box, PeopleError, PeopleTracker, PersonDetection, body_region, iou, square_tiles


def det(x, y, size=40, score=0.9):
    return PersonDetection(Box(x, y, size, size), score)


def test_iou():
    assert iou(Box(0, 0, 10, 10), Box(0, 0, 10, 10)) == 1.0
    assert iou(Box(0, 0, 10, 10), Box(20, 0, 10, 10)) == 0.0
    assert iou(Box(0, 0, 10, 10), Box(5, 0, 10, 10)) == pytest.approx(50 / 150)


def test_ids_stay_with_people_who_move_a_little_and_swap_order():
    tracker = PeopleTracker(max_people=3, track_timeout_s=1.0)
    first = tracker.update([det(100, 100), det(400, 100)], 0.0)
    ids = {t.id: t.face.x for t in first}
    for step in range(1, 20):  # both walk right 8 px a frame; detections come in either order
        dets = [det(100 + 8 * step, 100), det(400 + 8 * step, 100)]
        tracks = tracker.update(dets[::-1] if step % 2 else dets, step * 0.1)
    assert sorted((t.id, t.face.x) for t in tracks) == sorted((i, x + 8 * 19) for i, x in ids.items())


def test_a_jump_of_more_than_its_size_is_continued_by_the_centroid_fallback():
    tracker = PeopleTracker(max_people=3, track_timeout_s=1.0, max_jump_faces=1.5)
    (a,) = tracker.update([det(100, 100)], 0.0)
    (b,) = tracker.update([det(150, 100)], 0.1)  # no overlap, 1.25 face widths away
    assert b.id == a.id
    tracks = tracker.update([det(300, 100)], 0.2)  # 3.75 face widths: someone else
    assert {t.id for t in tracks} == {a.id, 'b2'}


def test_track_survives_a_short_absence_and_is_dropped_after_the_timeout():
    tracker = PeopleTracker(max_people=3, track_timeout_s=1.0)
    (a,) = tracker.update([det(100, 100)], 0.0)
    assert [t.visible for t in tracker.update([], 0.5)] == [False]
    assert tracker.update([det(102, 100)], 0.9)[0].id == a.id
    assert tracker.update([], 1.9) == [tracker.get(a.id)]
    assert tracker.update([], 2.0) == []
    assert tracker.update([det(100, 100)], 2.1)[0].id != a.id, 'ids are never reused'


def test_max_people_keeps_the_nearest():
    tracker = PeopleTracker(max_people=2, track_timeout_s=1.0)
    tracks = tracker.update([det(0, 0, 20), det(100, 0, 60), det(300, 0, 40)], 0.0)
    assert sorted(t.face.w for t in tracks) == [40, 60]


@pytest.mark.parametrize('kwargs', [dict(max_people=0), dict(max_people=-1), dict(max_people=1.5),
                                    dict(track_timeout_s=0), dict(track_timeout_s=float('nan'))])
def test_bad_tracker_settings(kwargs):
    with pytest.raises(PeopleError):
        PeopleTracker(**kwargs)


def test_body_region_reaches_above_the_head_and_is_clipped():
    region = body_region(Box(100, 100, 20, 20), 640, 480)
    assert region == Box(50, 50, 120, 230)
    edge = body_region(Box(0, 0, 40, 40), 100, 100)
    assert edge.x == 0 and edge.y == 0 and edge.x + edge.w <= 100 and edge.y + edge.h <= 100


def test_square_tiles_cover_wide_and_tall_images():
    assert square_tiles(1226, 576) == [(0, 0, 576), (288, 0, 576), (576, 0, 576), (650, 0, 576)]
    assert square_tiles(480, 640) == [(0, 0, 480), (0, 160, 480)]
    assert square_tiles(500, 500) == [(0, 0, 500)]
