"""The operator tracker on real pixels: sequences composed from real photos.

No single shared video shows two people, so the test pastes real photos side by side:
a person with both arms up (the claim gesture) next to one with arms down, then the two
swapped, then the operator gone. Frames advance a simulated clock at 30 frames/s, so
the claim and lost timeouts are counted as a replay in video time counts them.
"""

import cv2
import numpy as np
import pytest
from media import registry, shared

from sk_tracking.people.arbiter import OperatorArbiter
from sk_tracking.people.finder import FacePeopleDetector
from sk_tracking.people.operator_tracking import OperatorTracker
from sk_tracking.people.tracker import PeopleTracker
from sk_tracking.perception.landmark_detector import LandmarkDetector
from sk_tracking.perception.landmarks import Pose

FPS = 30.0
CLAIM_S = 1.0
LOST_S = 2.0
PARTS = ('right_hand', 'left_hand', 'pose')


pytestmark = pytest.mark.slow  # real media through MediaPipe over many frames: make test only, not make test-fast


def load(path, height=576):
    image = cv2.imread(path)
    scale = height / image.shape[0]
    return cv2.resize(image, (int(round(image.shape[1] * scale)), height))


def make_tracker(clock):
    return OperatorTracker(
        FacePeopleDetector(), PeopleTracker(3, track_timeout_s=LOST_S),
        OperatorArbiter('both_hands_up', 'one_hand_up', CLAIM_S, 1.0, LOST_S),
        lambda: LandmarkDetector('holistic', PARTS), LandmarkDetector('pose', ('pose',), static_image_mode=True),
        clock=lambda: clock[0])


def play(frames):
    """Runs the frames through a fresh tracker; returns (detection, state) per frame."""
    clock = [0.0]
    tracker = make_tracker(clock)
    out = []
    try:
        for image in frames:
            out.append((tracker.process(image), tracker.state))
            clock[0] += 1.0 / FPS
    finally:
        tracker.close()
    return out


def nose_x(detection):
    pose = detection.landmarks['pose']
    return None if pose is None else pose[Pose.NOSE, 0]


@pytest.fixture(scope='module')
def photos():
    body = 'body/%s'
    return {name: load(shared(body % f)) for name, f in (
        ('up', 'arms_up__tfjs_pose1_f60.jpg'), ('down', 'arms_down__tfjs_pose1_f10.jpg'),
        ('up2', 'arms_up__sports2d_f54.jpg'), ('down2', 'arms_down__sports2d_f0.jpg'))}


@pytest.fixture(scope='module')
def claim_sequence(photos):
    """1.5 s: left claims; 2 s: swapped poses (the bystander raises both arms); 3 s: left gone."""
    p = photos
    empty = np.full_like(p['down'], 90)
    phases = [('claim', np.hstack([p['up'], p['down2']]), 45),
              ('bystander_up', np.hstack([p['down'], p['up2']]), 60),
              ('operator_gone', np.hstack([empty, p['up2']]), 90)]
    frames, labels = [], []
    for label, image, n in phases:
        frames += [image] * n
        labels += [label] * n
    return labels, play(frames), p['down'].shape[1] / float(frames[0].shape[1])


def test_claim_gesture_gives_that_person_control(claim_sequence):
    labels, results, split = claim_sequence
    claims = [(i, e) for i, (_, s) in enumerate(results) for e in s.events if e.kind == 'claimed']
    assert claims, 'nobody claimed control'
    index, event = claims[0]
    assert labels[index] == 'claim'
    assert CLAIM_S <= index / FPS <= CLAIM_S + 0.5, 'claimed after %.2f s' % (index / FPS)
    left = [p for p in results[0][1].people if p.face.x < split * 1226]
    assert [p.id for p in left] == [event.track_id], 'the person with arms up (left) is the operator'
    before = [d for (d, s), lab in zip(results[:index], labels) if lab == 'claim']
    assert all(not any(v is not None for v in d.landmarks.values()) for d in before), \
        'landmarks reached H_Topic before anyone claimed control'


def test_bystander_never_reaches_h_topic_while_the_operator_is_in_view(claim_sequence):
    labels, results, split = claim_sequence
    operator = next(e.track_id for _, s in results for e in s.events if e.kind == 'claimed')
    during = [(d, s) for (d, s), lab in zip(results, labels) if lab == 'bystander_up']
    assert all(s.operator_id == operator for _, s in during), 'the bystander with both arms up took over'
    xs = [nose_x(d) for d, _ in during]
    assert sum(x is not None for x in xs) >= 0.9 * len(xs), 'the operator was not followed'
    assert all(x < split for x in xs if x is not None), 'landmarks of the bystander (right) were published'


def test_operator_leaving_for_lost_timeout_releases_and_nobody_is_published(claim_sequence):
    labels, results, _ = claim_sequence
    gone = labels.index('operator_gone')
    releases = [(i, e) for i, (_, s) in enumerate(results) for e in s.events if e.kind == 'released']
    assert releases, 'control was never released'
    index, event = releases[0]
    assert event.reason == 'lost'
    assert LOST_S - 0.1 <= (index - gone) / FPS <= LOST_S + 0.3, 'released %.2f s after leaving' % ((index - gone) / FPS)
    operator = event.track_id
    # After the release the bystander may claim in turn (both arms up), never before.
    later_claims = [i for i, (_, s) in enumerate(results) for e in s.events if e.kind == 'claimed' and i > index]
    assert all(i - index >= CLAIM_S * FPS - 1 for i in later_claims)
    for d, s in results[index:index + int(CLAIM_S * FPS) - 1]:
        assert s.operator_id != operator
        assert all(v is None for v in d.landmarks.values()), 'landmarks published with nobody in control'


def test_nobody_in_control_publishes_nobody(photos):
    frames = [np.hstack([photos['down'], photos['down2']])] * 60
    results = play(frames)
    assert all(len([p for p in s.people if p.visible]) == 2 for _, s in results[5:])
    assert all(s.operator_id == '' for _, s in results)
    assert all(all(v is None for v in d.landmarks.values()) for d, _ in results)


def test_three_people_keep_their_ids():
    image = cv2.imread(shared('body/one_arm_up_wave__tfjs.jpg'))
    frames = []
    for step in range(30):  # the camera pans a little: the photo slides 2 px a frame
        frames.append(np.ascontiguousarray(image[:, step * 2:step * 2 + image.shape[1] - 60]))
    results = play(frames)
    ids = [sorted(p.id for p in s.people if p.visible) for _, s in results]
    assert ids[0] == ['b1', 'b2', 'b3']
    assert all(i == ids[0] for i in ids), ids
    assert all(s.operator_id == '' for _, s in results), 'a wave with one arm is not the claim gesture'


def test_registry_photo_two_people_tracked_nobody_published():
    """A fresh clone's check on real pixels: two astronauts, neither claims."""
    astronaut = load(registry('astronaut.png'), 400)
    frames = [np.hstack([astronaut, cv2.flip(astronaut, 1)])] * 30
    results = play(frames)
    people = [sorted(p.id for p in s.people if p.visible) for _, s in results]
    assert people[-1] == ['b1', 'b2'] and all(p == people[-1] for p in people)
    assert all(all(v is None for v in d.landmarks.values()) for d, _ in results)


@pytest.fixture(scope='module')
def three_people():
    """The three-person photo's tracks and a tracker whose crops can be searched."""
    image = cv2.imread(shared('body/one_arm_up_wave__tfjs.jpg'))
    clock = [0.0]
    tracker = make_tracker(clock)
    tracks = tracker.tracker.update(tracker.people_detector.detect(image), 0.0)
    yield image, tracker, tracks
    tracker.close()


def test_each_persons_crop_gives_their_own_landmarks(three_people):
    """The seated man's body region holds both others; without their faces painted over,
    MediaPipe takes the man behind him for him."""
    image, tracker, tracks = three_people
    assert len(tracks) == 3
    h, w = image.shape[:2]
    for track in tracks:
        found = tracker._landmarks(tracker.candidate_detector, image, track, tracks)
        assert found is not None, 'no landmarks of %s on their own crop' % track.id
        nose = found['pose'][Pose.NOSE, :2] * (w, h)
        f = track.face
        assert f.x <= nose[0] <= f.x + f.w and f.y <= nose[1] <= f.y + f.h


def test_a_neighbour_in_the_crop_is_not_taken_for_the_person(three_people):
    """The seated man's face painted out (he left, his track coasts) and the others' faces
    not masked (missed this frame): the pose found in his crop is someone else's, and is
    dropped rather than published as his."""
    image, tracker, tracks = three_people
    seated = max(tracks, key=lambda t: t.face.w)
    f = seated.face
    gone = image.copy()
    cv2.rectangle(gone, (int(f.x - f.w), int(f.y - 0.5 * f.h)), (int(f.x + 2 * f.w), image.shape[0]), (90, 90, 90), -1)
    for t in tracks:
        t.visible = t is seated  # nobody else's face is masked
    try:
        assert tracker._landmarks(tracker.candidate_detector, gone, seated, tracks) is None
    finally:
        for t in tracks:
            t.visible = True


def video_frames(path, height=576):
    capture = cv2.VideoCapture(path)
    frames = []
    while True:
        ok, image = capture.read()
        if not ok:
            break
        scale = height / image.shape[0]
        frames.append(cv2.resize(image, (int(round(image.shape[1] * scale)), height)))
    capture.release()
    return frames


def test_bystander_doing_jumping_jacks_never_reaches_h_topic(photos):
    """The operator (left) claims, then stands still; beside them a real video of a person
    doing jumping jacks, arms up and down: every published frame is the operator's."""
    jacks = video_frames(shared('video/jumping_jacks_3s__sports2d_crop.mp4'))
    assert len(jacks) >= 60
    claim = [np.hstack([photos['up'], jacks[0]])] * 45
    watch = [np.hstack([photos['down'], frame]) for frame in jacks]
    results = play(claim + watch)
    split = photos['down'].shape[1] / float(claim[0].shape[1])
    operator = results[44][1].operator_id
    assert operator, 'the left person did not claim control'
    during = results[45:]
    assert all(s.operator_id == operator for _, s in during)
    bystander_seen = [any(p.visible and not p.is_operator for p in s.people) for _, s in during]
    assert sum(bystander_seen) >= len(during) // 2, 'the bystander was hardly tracked: the test proves little'
    xs = [nose_x(d) for d, _ in during]
    assert sum(x is not None for x in xs) >= 0.9 * len(xs)
    assert all(x < split for x in xs if x is not None), 'a bystander frame reached H_Topic'
