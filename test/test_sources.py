"""Frame sources (sk_tracking.perception.sources, video_source, image_folder_source,
frame_grabber, source_registry) on synthetic media written in a temporary folder."""

import time

import cv2
import numpy as np
import pytest

from sk_tracking.perception.frame_grabber import LatestFrameGrabber
from sk_tracking.perception.image_folder_source import ImageFolderSource
from sk_tracking.perception.source_registry import open_source
from sk_tracking.perception.sources import SourceError, crop, parse_roi
from sk_tracking.perception.video_source import VideoCaptureSource


def write_video(path, n_frames=12, fps=20.0, size=(160, 120)):
    writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*'MJPG'), fps, size)
    assert writer.isOpened()
    for i in range(n_frames):
        frame = np.zeros((size[1], size[0], 3), np.uint8)
        cv2.putText(frame, str(i), (10, 60), cv2.FONT_HERSHEY_SIMPLEX, 1.5, (255, 255, 255), 3)
        frame[:, :, 2] = i * 20  # frame number readable from the red channel
        writer.write(frame)
    writer.release()
    return str(path)


@pytest.fixture
def video(tmp_path):
    return write_video(tmp_path / 'clip.avi')


def test_video_gives_every_frame_in_order(video):
    with open_source(video, realtime=False) as source:
        assert isinstance(source, VideoCaptureSource)
        frames = list(source)
    assert [f.index for f in frames] == list(range(12))
    reds = [int(np.median(f.image[:, :, 2])) for f in frames]
    assert reds == sorted(reds) and reds[-1] > reds[0]
    assert frames[0].image.shape == (120, 160, 3)


def test_a_closed_video_reads_as_ended(video):
    source = open_source(video, realtime=False)
    assert source.read() is not None and source.read() is not None
    source.close()
    assert source.read() is None


def test_video_source_time_follows_its_frame_rate(video):
    with open_source(video) as source:
        frames = list(source)
    assert frames[10].source_time_s == pytest.approx(10 / 20.0, abs=0.02)


def test_realtime_video_is_paced_at_its_frame_rate(video):
    with open_source(video, realtime=True) as source:
        t0 = time.monotonic()
        n = sum(1 for _ in source)
        elapsed = time.monotonic() - t0
    assert n == 12
    assert elapsed >= 11 / 20.0 - 0.05  # 11 intervals at 20 fps


def test_fast_video_is_not_paced(video):
    with open_source(video, realtime=False) as source:
        assert not source.live


def test_loop_starts_again_at_the_end(video):
    with open_source(video, loop=True) as source:
        frames = [source.read() for _ in range(30)]
    assert all(f is not None for f in frames)


def test_roi_crops_every_frame(video):
    with open_source(video, roi='10,20,50,40') as source:
        assert source.read().image.shape == (40, 50, 3)


def test_roi_parsing():
    assert parse_roi('1, 2, 3, 4') == (1, 2, 3, 4)
    assert parse_roi('') is None
    for bad in ('1,2,3', '1,2,0,4', 'a,b,c,d', '-1,0,5,5'):
        with pytest.raises(SourceError, match='roi'):
            parse_roi(bad)


def test_roi_outside_the_image_is_an_error():
    with pytest.raises(SourceError, match='outside'):
        crop(np.zeros((10, 10, 3), np.uint8), (20, 0, 5, 5))


def test_missing_video_names_itself(tmp_path):
    with pytest.raises(SourceError, match='nope.mp4: no such file'):
        open_source(str(tmp_path / 'nope.mp4'))


def test_a_file_that_is_not_a_video_names_itself(tmp_path):
    bad = tmp_path / 'notes.mp4'
    bad.write_text('not a video')
    with pytest.raises(SourceError, match='notes.mp4'):
        open_source(str(bad))


def test_absent_camera_fails_quickly_naming_it():
    t0 = time.monotonic()
    with pytest.raises(SourceError, match='camera 9'):
        open_source(9)
    assert time.monotonic() - t0 < 10


def test_image_folder_in_name_order(tmp_path):
    for i, name in enumerate(['b.png', 'a.jpg', 'c.png']):
        cv2.imwrite(str(tmp_path / name), np.full((8, 8, 3), 40 * (i + 1), np.uint8))
    (tmp_path / 'readme.txt').write_text('ignored')
    with open_source(str(tmp_path)) as source:
        assert isinstance(source, ImageFolderSource)
        frames = list(source)
    assert [int(f.image[0, 0, 0]) for f in frames] == [80, 40, 120]


def test_empty_folder_and_unreadable_image_are_errors(tmp_path):
    with pytest.raises(SourceError, match='no images'):
        open_source(str(tmp_path))
    bad = tmp_path / 'broken.jpg'
    bad.write_bytes(b'garbage')
    with pytest.raises(SourceError, match='broken.jpg is not a readable image'):
        open_source(str(bad)).read()


def test_single_image_file_is_one_frame(tmp_path):
    path = tmp_path / 'one.png'
    cv2.imwrite(str(path), np.zeros((5, 5, 3), np.uint8))
    assert len(list(open_source(str(path)))) == 1


class FastSource:
    """A live source that delivers frames faster than the consumer takes them."""
    live = True
    description = 'fast'

    def __init__(self, n):
        self.n = n
        self.i = 0

    def read(self):
        if self.i >= self.n:
            return None
        time.sleep(0.002)
        self.i += 1
        from sk_tracking.perception.sources import Frame
        return Frame(np.zeros((2, 2, 3), np.uint8), self.i - 1, time.time(), 0.0)

    def close(self):
        pass


def test_grabber_keeps_only_the_newest_frame():
    grabber = LatestFrameGrabber(FastSource(200))
    taken = []
    while not grabber.ended:
        frame = grabber.get(0.5)
        if frame is not None:
            taken.append(frame.index)
            time.sleep(0.02)  # a slow consumer
    grabber.close()
    assert taken == sorted(taken)
    assert len(taken) < 100
    assert grabber.dropped == 200 - len(taken)


def test_a_video_file_named_like_a_camera_index_is_the_video(tmp_path, monkeypatch):
    # Issue #17: a video file named `7` opened camera 7.
    monkeypatch.chdir(tmp_path)
    write_video(tmp_path / 'clip.avi')
    (tmp_path / 'clip.avi').rename(tmp_path / '7')
    for spec in ('7', 7):
        with open_source(spec) as source:
            assert not source.is_camera, spec
            assert len(list(source)) == 12


def test_camera_prefix_always_means_the_camera(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    write_video(tmp_path / 'clip.avi')
    (tmp_path / 'clip.avi').rename(tmp_path / '7')
    with pytest.raises(SourceError, match='camera 7'):
        open_source('camera:7')  # there is no camera 7 here, whatever files exist
    with pytest.raises(SourceError, match='camera index'):
        open_source('camera:front')


def test_frame_size_is_after_the_crop(video, tmp_path):
    with open_source(video, roi='10,20,50,40') as source:
        assert source.frame_size == (50, 40)
        assert source.read().image.shape[:2] == (40, 50)
    folder = tmp_path / 'imgs'
    folder.mkdir()
    cv2.imwrite(str(folder / 'a.png'), np.zeros((30, 70, 3), np.uint8))
    with open_source(str(folder)) as source:
        assert source.frame_size == (70, 30)
        assert source.fps == 30.0


def test_camera_specs_are_recognised_without_opening(tmp_path, monkeypatch):
    from sk_tracking.perception.source_registry import is_camera_spec
    monkeypatch.chdir(tmp_path)
    assert is_camera_spec(0) and is_camera_spec('3') and is_camera_spec('camera:7') and is_camera_spec('/dev/video2')
    (tmp_path / '7').write_bytes(b'')
    assert not is_camera_spec('7') and not is_camera_spec('clip.mp4') and not is_camera_spec(True)


def test_only_image_folders_are_still_images(video, tmp_path):
    # The offline commands run MediaPipe in static image mode (no tracking from one
    # photo to the next) exactly when this is true; a folder of unrelated photos that
    # were tracked as a video gave another photo's pose.
    cv2.imwrite(str(tmp_path / 'a.png'), np.zeros((8, 8, 3), np.uint8))
    assert ImageFolderSource(str(tmp_path)).still_images
    assert not VideoCaptureSource(video).still_images
