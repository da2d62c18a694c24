"""``record`` on hostile input: one clear line, exit 2 (or 1 for a failed write), nothing half-written.

Real MediaPipe on a real video (the registry's Sports2D demo, so a fresh clone runs
them too); the labelled spans are short so that few frames go through MediaPipe.
"""

import os

import cv2
import pytest
from media import registry

from sk_tracking import cli
from sk_tracking.data import validation

DEMO = 'sports2d_demo.mp4'


def write_labels(path, rows, header=True):
    with open(path, 'w') as f:
        if header:
            f.write('start_s,end_s,class\n')
        for row in rows:
            f.write('%s,%s,%s\n' % row)
    return str(path)


def record(*argv):
    return cli.main(['record'] + list(argv))


def video_length_s(path):
    cap = cv2.VideoCapture(path)
    n, fps = cap.get(cv2.CAP_PROP_FRAME_COUNT), cap.get(cv2.CAP_PROP_FPS)
    cap.release()
    return n / fps


def project_files(folder, name):
    return [p for p in (os.path.join(folder, name + '.csv'), os.path.join(folder, name + '.json'))
            if os.path.exists(p)]


def test_labels_matching_no_frame_are_an_error_and_leave_nothing(tmp_path, capsys):
    video = registry(DEMO)
    end_s = video_length_s(video)
    labels = write_labels(tmp_path / 'l.csv', [(end_s + 5, end_s + 6, 'LATE')])
    assert record('--source', video, '--labels', labels, '--project', 'p', '--data-dir', str(tmp_path),
                  '--solution', 'pose') == 2
    err = capsys.readouterr().err
    assert 'lies inside a labelled span; nothing written' in err
    assert 'span %g-%g s (LATE) starts after the video ends' % (end_s + 5, end_s + 6) in err
    assert 'Traceback' not in err
    assert project_files(str(tmp_path), 'p') == []  # no header-only project left behind


def test_a_failed_session_never_touches_an_existing_project(tmp_path, capsys):
    video = registry(DEMO)
    end_s = video_length_s(video)
    ok = write_labels(tmp_path / 'ok.csv', [(0.3, 0.4, 'A')])
    assert record('--source', video, '--labels', ok, '--project', 'p', '--data-dir', str(tmp_path),
                  '--solution', 'pose') == 0
    before = [open(p, 'rb').read() for p in project_files(str(tmp_path), 'p')]
    late = write_labels(tmp_path / 'late.csv', [(end_s + 1, end_s + 2, 'B')])
    assert record('--source', video, '--labels', late, '--project', 'p', '--data-dir', str(tmp_path),
                  '--solution', 'pose') == 2
    assert [open(p, 'rb').read() for p in project_files(str(tmp_path), 'p')] == before
    capsys.readouterr()


def test_a_span_past_the_end_is_warned_about_by_name(tmp_path, capsys):
    video = registry(DEMO)
    end_s = video_length_s(video)
    # The span starts while the person is still in view (the last 0.2 s hold nobody).
    labels = write_labels(tmp_path / 'l.csv', [(end_s - 0.5, end_s + 3, 'TAIL')])
    assert record('--source', video, '--labels', labels, '--project', 'p', '--data-dir', str(tmp_path),
                  '--solution', 'pose') == 0
    err = capsys.readouterr().err
    assert "span %g-%g s (TAIL) runs past the video's end at %.2f s" % (end_s - 0.5, end_s + 3, end_s) in err
    assert 'truncated' not in err


@pytest.mark.slow
def test_a_truncated_video_is_warned_about(tmp_path, capsys):
    """An AVI cut in half: its header still announces every frame, half of them decode."""
    source = cv2.VideoCapture(registry(DEMO))
    fps = source.get(cv2.CAP_PROP_FPS)
    full = str(tmp_path / 'full.avi')
    writer = None
    n = 0
    while n < 60:
        ok, image = source.read()
        if not ok:
            break
        if writer is None:
            writer = cv2.VideoWriter(full, cv2.VideoWriter_fourcc(*'MJPG'), fps, (image.shape[1], image.shape[0]))
        writer.write(image)
        n += 1
    writer.release()
    source.release()
    data = open(full, 'rb').read()
    cut = str(tmp_path / 'cut.avi')
    open(cut, 'wb').write(data[:len(data) // 2])
    reader = cv2.VideoCapture(cut)
    decoded = 0
    while reader.read()[0]:
        decoded += 1
    reader.release()
    assert decoded < n - 1, 'the cut file must decode fewer frames than it announces'
    labels = write_labels(tmp_path / 'l.csv', [(0.0, 0.1, 'A'), ((n - 5) / fps, n / fps, 'B')])
    assert record('--source', cut, '--labels', labels, '--project', 'p', '--data-dir', str(tmp_path),
                  '--solution', 'pose') == 0
    err = capsys.readouterr().err
    assert 'the video announces %d frames' % n in err and 'truncated or damaged' in err
    assert 'span %g-%g s (B) starts after the video ends' % ((n - 5) / fps, n / fps) in err


def test_a_torn_last_line_is_cut_with_a_warning_naming_the_bytes(tmp_path, capsys):
    video = registry(DEMO)
    labels = write_labels(tmp_path / 'l.csv', [(0.3, 0.4, 'A')])
    args = ['--source', video, '--labels', labels, '--project', 'p', '--data-dir', str(tmp_path), '--solution', 'pose']
    assert record(*args) == 0
    with open(tmp_path / 'p.csv', 'a') as f:
        f.write('A,0.5,0.')
    capsys.readouterr()
    assert record(*args) == 0
    assert 'warning: cut the partial last line' in capsys.readouterr().err
    assert validation.validate(str(tmp_path / 'p.csv'))[0] == []


@pytest.mark.parametrize('case', ['long_project', 'csv_is_a_folder', 'symlink_outside', 'data_dir_is_a_file',
                                  'latin1_labels', 'nul_in_class'])
def test_hostile_record_input_is_one_clear_line(tmp_path, capsys, case):
    data = tmp_path / 'data'
    data.mkdir()
    project = 'p'
    labels = write_labels(tmp_path / 'l.csv', [(0.3, 0.4, 'A')])
    data_dir = str(data)
    if case == 'long_project':
        project = 'p' * 300
    elif case == 'csv_is_a_folder':
        (data / 'p.csv').mkdir()
    elif case == 'symlink_outside':
        (tmp_path / 'victim.csv').write_text('keep\n')
        (data / 'p.csv').symlink_to(tmp_path / 'victim.csv')
    elif case == 'data_dir_is_a_file':
        data_dir = str(tmp_path / 'l.csv')
    elif case == 'latin1_labels':
        (tmp_path / 'l.csv').write_bytes(b'0.3,0.4,caf\xe9\n')
    elif case == 'nul_in_class':
        (tmp_path / 'l.csv').write_bytes(b'0.3,0.4,A\x00B\n')
    assert record('--source', registry(DEMO), '--labels', labels, '--project', project, '--data-dir', data_dir,
                  '--solution', 'pose') == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert err.startswith('sk_tracking record: ')
    if case == 'symlink_outside':
        assert (tmp_path / 'victim.csv').read_text() == 'keep\n'
        assert 'outside the data directory' in err
    if case in ('long_project', 'latin1_labels', 'nul_in_class'):
        assert os.listdir(data) == []
