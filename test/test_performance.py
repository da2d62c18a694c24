"""Performances: spans of a video's real frames, validated and played in order (their planned path: test_planned_path.py)."""


import cv2
import numpy as np
import pytest
import yaml

from sk_tracking.perception.performance import PerformanceError, PerformanceSource, load_performance
from sk_tracking.perception.source_registry import open_source

FPS = 10.0


def write_video(path, n_frames=20, size=(80, 60)):
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*'MJPG'), FPS, size)
    for i in range(n_frames):
        frame = np.zeros((size[1], size[0], 3), np.uint8)
        frame[:, :, 2] = i * 10  # the frame number, readable from the red channel
        writer.write(frame)
    writer.release()
    return path


def frame_number(image):
    return int(round(np.median(image[:, :, 2]) / 10.0))


@pytest.fixture
def video(tmp_path):
    return write_video(tmp_path / 'clip.avi')


def write_perf(tmp_path, doc):
    path = tmp_path / 'perf.yaml'
    path.write_text(yaml.safe_dump(doc))
    return str(path)


def test_pingpong_and_hold_play_the_spans_in_order(tmp_path, video):
    path = write_perf(tmp_path, {'video': 'clip.avi', 'segments': [
        {'name': 'a', 'class': 'UP', 'from_s': 0.2, 'to_s': 0.4, 'play_s': 0.7, 'mode': 'pingpong'},
        {'name': 'b', 'class': 'DOWN', 'from_s': 1.5, 'play_s': 0.3, 'mode': 'hold'}]})
    perf = load_performance(path)
    assert perf.fps == FPS and perf.n_frames == 10
    assert [s.video_frames for s in perf.segments] == [[2, 3, 4, 3, 2, 3, 4], [15, 15, 15]]
    assert perf.segments[1].start_s == pytest.approx(0.7)
    with open_source('performance:' + path) as source:
        assert isinstance(source, PerformanceSource) and not source.live
        frames = list(source)
    assert [frame_number(f.image) for f in frames] == [2, 3, 4, 3, 2, 3, 4, 15, 15, 15]
    assert [f.index for f in frames] == list(range(10))
    assert frames[9].source_time_s == pytest.approx(0.9)


def test_rois_crop_each_segment(tmp_path, video):
    path = write_perf(tmp_path, {'video': str(video), 'roi': [0, 0, 40, 30], 'segments': [
        {'from_s': 0.0, 'play_s': 0.1}, {'from_s': 0.0, 'play_s': 0.1, 'roi': [40, 30, 40, 30]}]})
    with PerformanceSource(path) as source:
        assert source.frame_size == (40, 30)
        assert [f.image.shape[:2] for f in source] == [(30, 40), (30, 40)]


@pytest.mark.parametrize('doc, message', [
    ({'segments': [{'from_s': 0, 'play_s': 1}]}, 'video must name'),
    ({'video': 'none.avi', 'segments': [{'from_s': 0, 'play_s': 1}]}, 'no such file'),
    ({'video': 'clip.avi', 'segments': []}, 'non-empty list'),
    ({'video': 'clip.avi', 'speed': 2, 'segments': [{'from_s': 0, 'play_s': 1}]}, 'unknown keys'),
    ({'video': 'clip.avi', 'segments': [{'from_s': 0, 'play_s': 1, 'colour': 'red'}]}, 'segment 1.*unknown keys'),
    ({'video': 'clip.avi', 'segments': [{'play_s': 1}]}, 'missing from_s'),
    ({'video': 'clip.avi', 'segments': [{'from_s': 0, 'to_s': 9.0, 'play_s': 1}]}, r'to_s must be in \[0, 2\]'),
    ({'video': 'clip.avi', 'segments': [{'from_s': 1.0, 'to_s': 0.5, 'play_s': 1}]}, 'to_s must be in'),
    ({'video': 'clip.avi', 'segments': [{'from_s': 0, 'play_s': '.inf'}]}, 'play_s must be a number'),
    ({'video': 'clip.avi', 'segments': [{'from_s': 0, 'play_s': 1e6}]}, 'play_s must be in'),
    ({'video': 'clip.avi', 'segments': [{'from_s': 0, 'play_s': 1, 'mode': 'reverse'}]}, 'mode must be one of'),
    ({'video': 'clip.avi', 'segments': [{'from_s': 0, 'play_s': 1, 'roi': [500, 0, 10, 10]}]}, 'outside'),
    ({'video': 'clip.avi', 'roi': 'x', 'segments': [{'from_s': 0, 'play_s': 1}]}, 'roi must be'),
    ([1, 2], 'expected a dict'),
])
def test_bad_performances_name_the_file_and_segment(tmp_path, video, doc, message):
    path = write_perf(tmp_path, doc)
    with pytest.raises(PerformanceError, match=message) as info:
        load_performance(path)
    assert path in str(info.value)


def test_not_yaml_and_missing_file(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('segments: [\n')
    with pytest.raises(PerformanceError, match='not valid YAML'):
        load_performance(str(bad))
    with pytest.raises(PerformanceError, match='cannot read'):
        load_performance(str(tmp_path / 'absent.yaml'))
