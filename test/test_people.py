"""People (sk_tracking.people.boxes, .finder, .tracker): stable ids, timeouts, the body region, faces joined with bodies."""

import pytest

from sk_tracking.people.boxes import Box, PeopleError, PersonDetection, body_region, head_box, iou, square_tiles
from sk_tracking.people.tracker import PeopleTracker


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


def test_faces_and_bodies_join_into_one_person_each():
    import numpy as np
    from sk_tracking.people.body_detector import BodyDetection, body_box
    from sk_tracking.people.finder import join_faces_and_bodies
    # A standing body: hips (300, 400), whole-body circle radius 200, shoulders 120 above
    # the hips, upper-body circle radius 150.
    keypoints = np.array([[300.0, 400.0], [300.0, 200.0], [300.0, 280.0], [300.0, 130.0]])
    body = BodyDetection(body_box(keypoints), 0.9, keypoints)
    head = head_box(body)
    assert abs(head.x + head.w / 2 - 300) < 1 and 220 < head.y + head.h / 2 < 240
    own_face = det(head.x + 5, head.y - 5, size=head.w, score=0.6)
    other_face = det(600, 100, size=40)
    people = join_faces_and_bodies([own_face, other_face], [body])
    assert len(people) == 2
    joined = next(p for p in people if p.body is not None)
    assert joined.face == own_face.face and joined.face_found and joined.score == 0.9
    (alone,) = join_faces_and_bodies([], [body])
    assert alone.face == head and not alone.face_found


def body_det(cx, cy, face=40, side=400, score=0.9, face_found=False):
    return PersonDetection(Box(cx - face / 2, cy - face / 2, face, face), score,
                           Box(cx - side / 2, cy - side / 4, side, side), face_found)


def test_a_body_keeps_its_id_through_a_gap_and_moves_on_with_its_velocity():
    """A person walking 15 px a frame (the registry video's woman), unseen for 20 frames
    (0.67 s: a tree), comes back 300 px on: the motion model continues the track."""
    tracker = PeopleTracker(max_people=3, track_timeout_s=2.0)
    for k in range(10):
        (track,) = tracker.update([body_det(1500 - 15 * k, 550)], k / 30.0)
    first = track.id
    for k in range(10, 30):
        tracker.update([], k / 30.0)
    (track,) = tracker.update([body_det(1500 - 15 * 30, 550)], 30 / 30.0)
    assert track.id == first and track.visible


def test_a_fast_body_is_continued_by_its_body_centre():
    """A flip: the head estimate jumps 2.5 face widths in a frame, the hips only 0.2 body sizes."""
    tracker = PeopleTracker(max_people=3, track_timeout_s=2.0)
    (a,) = tracker.update([body_det(500, 300)], 0.0)
    (b,) = tracker.update([body_det(600, 300, side=400)], 1 / 30.0)
    assert b.id == a.id


def test_a_weak_body_alone_starts_no_track_but_continues_one():
    tracker = PeopleTracker(max_people=3, track_timeout_s=2.0, min_new_body_score=0.7)
    assert tracker.update([body_det(500, 300, score=0.6)], 0.0) == []
    (a,) = tracker.update([body_det(500, 300, score=0.9)], 0.1)
    (b,) = tracker.update([body_det(505, 300, score=0.55)], 0.2)
    assert b.id == a.id and b.visible
    assert tracker.update([det(100, 100, score=0.55)], 0.3)[-1].id != a.id, 'a found face starts a track'
