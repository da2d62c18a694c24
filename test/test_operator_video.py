"""The operator tracker on the registry Sports2D video: one id per person, the walker tracked.

The video (make setup fetches it, test/media.py) shows a man on a box (jumping jacks,
then a back flip off the box, landing behind it and running out to the right) and a
woman walking past from right to left, in profile, behind a tree at first. Her face is
found in 8 of her 164 frames; the body cue finds her body in nearly all of them.

Who is who comes from where they are (a rule checked by looking at the frames with the
tracks drawn on them): before frame 160 the man's head is above y = 450 px (on the box,
the woman's is at y 530-570); from frame 160 the man is right of x = 600 px (mid-flip,
then on the ground at the right) and the woman left of it. The woman is in view, her head
in the frame, in frames 36-199 (she appears behind the tree at 36 and is gone after 199).

The frames advance a video clock at 30 frames/s, as the publisher's video time does, and
the tracker runs once per module (about a minute on a 2-core machine).
"""

import cv2
import pytest
from media import registry

from sk_tracking.core.params import MISSING
from sk_tracking.people.operator_config import OperatorConfig
from sk_tracking.people.operator_factory import build_operator_tracker
from sk_tracking.perception.publisher_config import publisher_config

FPS = 30.0
WOMAN_FRAMES = range(36, 200)
#: The launch file's defaults (lost_timeout_s 2 s, three people, both cues).
CONFIG = OperatorConfig('both_hands_up', 'one_hand_up', 1.0, 1.0, 2.0, 3, 0.5, 'people', 'operator', True, 0.5)


pytestmark = pytest.mark.slow  # real media through MediaPipe over many frames: make test only, not make test-fast


def who(index, face):
    """'man' or 'woman' from where a tracked face (x, y, w, h in pixels) lies in frame ``index``."""
    cx, cy = face.x + face.w / 2.0, face.y + face.h / 2.0
    if index >= 160:
        return 'man' if cx > 600 else 'woman'
    return 'man' if cy < 450 else 'woman'


@pytest.fixture(scope='module')
def tracked():
    """Per frame: the visible people as (id, face box)."""
    clock = [1.0]
    publisher = publisher_config(lambda name: {'solution': 'pose'}.get(name, MISSING))
    tracker = build_operator_tracker(CONFIG, publisher, lambda: clock[0])
    capture = cv2.VideoCapture(registry('sports2d_demo.mp4'))
    frames = []
    try:
        while True:
            ok, image = capture.read()
            if not ok:
                break
            tracker.process(image)
            frames.append([(p.id, p.face) for p in tracker.state.people if p.visible])
            clock[0] += 1.0 / FPS
    finally:
        capture.release()
        tracker.close()
    assert len(frames) == 230
    return frames


def ids_of(tracked):
    ids = {'man': set(), 'woman': set()}
    for index, people in enumerate(tracked):
        for track_id, face in people:
            ids[who(index, face)].add(track_id)
    return ids


def test_each_person_keeps_one_id_while_in_view(tracked):
    ids = ids_of(tracked)
    assert len(ids['man']) == 1 and len(ids['woman']) == 1, ids
    assert not ids['man'] & ids['woman'], 'one id went from one person to the other: %s' % ids


def test_the_walking_woman_is_tracked_in_most_of_her_frames(tracked):
    seen = [i for i in WOMAN_FRAMES if any(who(i, face) == 'woman' for _, face in tracked[i])]
    fraction = len(seen) / float(len(WOMAN_FRAMES))
    assert fraction >= 0.8, 'the woman was tracked in %d of her %d frames' % (len(seen), len(WOMAN_FRAMES))


def test_the_man_is_tracked_on_the_box_and_after_the_flip(tracked):
    on_box = [i for i in range(0, 100) if any(who(i, f) == 'man' for _, f in tracked[i])]
    landed = [i for i in range(192, 225) if any(who(i, f) == 'man' for _, f in tracked[i])]
    assert len(on_box) >= 90 and len(landed) >= 25, (len(on_box), len(landed))
