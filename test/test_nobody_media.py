"""Issue #21 on real pixels: record -> train -> predict on the registry video, and a blank image.

Before the fix, ``record`` without ``--required-parts`` wrote the frames where MediaPipe
found no pose as all-zero rows of the span's class (4 of 105 on this video), ``train``
recorded "required parts none", and ``predict`` answered GO for a blank image.
"""

import json

import cv2
import numpy as np
import pytest
from media import registry

from sk_tracking import cli
from sk_tracking.data.dataset import read_dataset
from sk_tracking.learning.bundle import load
from sk_tracking.perception.layout import NOBODY

DEMO = 'sports2d_demo.mp4'


@pytest.fixture(scope='module')
def project(tmp_path_factory):
    folder = tmp_path_factory.mktemp('nobody')
    labels = folder / 'labels.csv'
    labels.write_text('start_s,end_s,class\n0,1.5,GO\n4,6,STOP\n')
    video = registry(DEMO)
    assert cli.main(['record', '--source', video, '--solution', 'pose', '--labels', str(labels),
                     '--project', 'zr', '--data-dir', str(folder), '--json']) == 0
    return folder


def run(capsys, *argv):
    capsys.readouterr()
    status = cli.main(list(argv))
    return status, capsys.readouterr()


@pytest.mark.slow
def test_record_skips_the_frames_without_a_person(project):
    meta = json.load(open(project / 'zr.json'))
    data = read_dataset(str(project / 'zr.csv'))
    # 105 frames lie in the spans; MediaPipe finds no pose in some (the first frames, one in STOP)
    assert 95 <= len(data.y) < 105 and meta['classes']['GO'] >= 40 and meta['classes']['STOP'] >= 55
    assert (data.layout.frame_problems(data.X) == '').all()  # no row holds nobody


def test_train_needs_no_flag_and_the_bundle_requires_the_pose(project, capsys):
    status, out = run(capsys, 'train', '--csv', str(project / 'zr.csv'), '--data-dir', str(project),
                      '--algorithms', 'lr,rf', '--no-progress')
    assert status == 0, out.err
    assert 'required parts: pose' in out.out and 'dropped' not in out.out
    assert load('zr', str(project)).required_parts == ('pose',)


def test_predict_gives_no_class_on_a_blank_image_and_a_class_to_the_person(project, capsys):
    if not (project / 'models' / 'zr.skbundle').exists():
        assert run(capsys, 'train', '--csv', str(project / 'zr.csv'), '--data-dir', str(project),
                   '--algorithms', 'lr,rf', '--no-progress')[0] == 0
    blank = str(project / 'blank.png')
    cv2.imwrite(blank, np.zeros((480, 640, 3), np.uint8))
    status, out = run(capsys, 'predict', '--model', 'zr', '--data-dir', str(project), blank, '--json')
    assert status == 0, out.err
    [row] = json.loads(out.out)['predictions']
    assert (row['name'], row['probability']) == ('', 0.0) and row['reason'] in ('missing pose', NOBODY)
    # a frame with the person in it (frame 12, 0.4 s; one that MediaPipe's still-image
    # mode finds the person in) gets a class (which one is the model's business: the
    # spans are times of a sports video, not gestures)
    cap = cv2.VideoCapture(registry(DEMO))
    cap.set(cv2.CAP_PROP_POS_FRAMES, 12)
    ok, image = cap.read()
    cap.release()
    assert ok
    person = str(project / 'person.png')
    cv2.imwrite(person, image)
    status, out = run(capsys, 'predict', '--model', 'zr', '--data-dir', str(project), person, '--json')
    [row] = json.loads(out.out)['predictions']
    assert row['name'] in ('GO', 'STOP') and row['probability'] > 0.5, row
