"""Fall detection on real people: standing and jumping people never fall; a standing
photo turned by 90 degrees (a person lying across the image) raises the alarm.

"Never falls" holds only if there was someone to see: every test first checks that
its media are there (``media.shared`` skips when ../shared/media is absent and fails
when a file is missing) and that MediaPipe found the person, so an empty folder or a
video of nobody cannot pass.
"""

import cv2
import pytest
from body_landmarks import photo, video
from media import registry, shared

from sk_tracking.rules.fall import FallDetector

# The standing people of ../shared/media/body (its README): arms down, out and up.
STANDING_PHOTOS = (
    'body/arms_down__sports2d_f0.jpg',
    'body/arms_down__tfjs_pose1_f10.jpg',
    'body/arms_out__sports2d_f15.jpg',
    'body/arms_out_full_body__tfjs.jpg',
    'body/arms_up__sports2d_f54.jpg',
    'body/arms_up__tfjs_pose1_f60.jpg',
)

# Shared videos and their frame counts (README: the pose is found in every frame).
UPRIGHT_VIDEOS = {
    'video/jumping_jacks_3s__sports2d_crop.mp4': 90,
    'video/arms_up_down_4s__tfjs_pose_1.mp4': 120,
}


pytestmark = pytest.mark.slow  # real media through MediaPipe over many frames: make test only, not make test-fast


def feed(detector, frame, n):
    return [detector.update(*frame) for _ in range(n)]


def seen(rel, rotation=None):
    """(pose, width, height) of a shared photo; fails when MediaPipe finds nobody."""
    pose, w, h = photo(shared(rel), rotation)
    assert pose is not None, 'MediaPipe found no pose in %s' % rel
    return pose, w, h


@pytest.mark.parametrize('rel', STANDING_PHOTOS)
def test_standing_photo_is_not_a_fall(rel):
    assert feed(FallDetector(), seen(rel), 6) == [False] * 6


@pytest.mark.parametrize('rel', STANDING_PHOTOS)
@pytest.mark.parametrize('rotation', [cv2.ROTATE_90_CLOCKWISE, cv2.ROTATE_90_COUNTERCLOCKWISE])
def test_rotated_standing_photo_is_a_fall(rel, rotation):
    # The first window of three frames decides: fallen from the third frame on.
    assert feed(FallDetector(), seen(rel, rotation), 4) == [False, False, True, True]


@pytest.mark.parametrize('rel', sorted(UPRIGHT_VIDEOS))
def test_no_fall_in_standing_and_jumping_videos(rel):
    frames = video(shared(rel))
    assert len(frames) == UPRIGHT_VIDEOS[rel], 'frames read from %s' % rel
    with_pose = sum(pose is not None for pose, _, _ in frames)
    assert with_pose >= 0.9 * len(frames), 'MediaPipe found a pose in only %d of %d frames' % (
        with_pose, len(frames))
    detector = FallDetector()
    assert not any(detector.update(*f) for f in frames)


def test_registry_video_falls_only_where_the_body_is_horizontal():
    # Sports2D's demo: jumping jacks and walking up to frame 160 (upright: no fall), then
    # a parkour flip over the hut (frames ~165-168, body horizontal in the air) and a
    # landing on hands and feet (~202-210), which the torso rule reports as lying.
    frames = video(registry('sports2d_demo.mp4'))
    assert len(frames) >= 215, 'only %d frames read from sports2d_demo.mp4' % len(frames)
    upright_with_pose = sum(pose is not None for pose, _, _ in frames[:160])
    assert upright_with_pose >= 144, 'a pose in only %d of the first 160 frames' % upright_with_pose
    detector = FallDetector()
    states = [detector.update(*f) for f in frames]
    assert not any(states[:160])
    assert any(states[160:215])


def test_rotated_registry_photo_is_a_fall():
    pose, w, h = photo(registry('astronaut.png'), cv2.ROTATE_90_CLOCKWISE)
    assert pose is not None, 'MediaPipe found no pose in the rotated astronaut.png'
    assert feed(FallDetector(), (pose, w, h), 3) == [False, False, True]
