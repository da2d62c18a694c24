"""Fall detection on real people: standing and jumping people never fall; a standing
photo turned by 90 degrees (a person lying across the image) raises the alarm."""

import glob
import os

import cv2
import pytest

from body_landmarks import photo, video
from media import registry, shared
from sk_tracking.fall import FallDetector


def standing_photos():
    body = shared('body')
    return sorted(glob.glob(os.path.join(body, 'arms_*')))


def feed(detector, frame, n):
    return [detector.update(*frame) for _ in range(n)]


def test_standing_photos_are_not_falls():
    for path in standing_photos():
        assert feed(FallDetector(), photo(path), 6) == [False] * 6, path


@pytest.mark.parametrize('rotation', [cv2.ROTATE_90_CLOCKWISE, cv2.ROTATE_90_COUNTERCLOCKWISE])
def test_rotated_standing_photo_is_a_fall(rotation):
    for path in standing_photos():
        pose, w, h = photo(path, rotation)
        assert pose is not None, path
        # The first window of three frames decides: fallen from the third frame on.
        assert feed(FallDetector(), (pose, w, h), 4) == [False, False, True, True], path


@pytest.mark.parametrize('rel', ['video/jumping_jacks_3s__sports2d_crop.mp4',
                                 'video/arms_up_down_4s__tfjs_pose_1.mp4'])
def test_no_fall_in_standing_and_jumping_videos(rel):
    detector = FallDetector()
    states = [detector.update(*f) for f in video(shared(rel))]
    assert not any(states)


def test_registry_video_falls_only_where_the_body_is_horizontal():
    # Sports2D's demo: jumping jacks and walking up to frame 160 (upright: no fall), then
    # a parkour flip over the hut (frames ~165-168, body horizontal in the air) and a
    # landing on hands and feet (~202-210), which the torso rule reports as lying.
    detector = FallDetector()
    states = [detector.update(*f) for f in video(registry('sports2d_demo.mp4'))]
    assert not any(states[:160])
    assert any(states[160:215])


def test_rotated_registry_photo_is_a_fall():
    pose, w, h = photo(registry('astronaut.png'), cv2.ROTATE_90_CLOCKWISE)
    assert feed(FallDetector(), (pose, w, h), 3) == [False, False, True]
