"""`python -m sk_tracking landmarks`: one JSON object per frame with exactly the agreed keys."""

import json
import subprocess
import sys

import cv2
import media
import numpy as np
import pytest

ROOT = media.ROOT


pytestmark = pytest.mark.system  # starts programs (ROS, Xvfb, commands): make test only, not make test-fast


def run_cli(*args):
    return subprocess.run([sys.executable, '-m', 'sk_tracking', 'landmarks'] + list(args),
                          cwd=ROOT, capture_output=True, text=True, timeout=120)


def test_image_with_a_person_prints_one_object_with_exactly_the_keys():
    proc = run_cli(media.shared('body/arms_up__sports2d_f54.jpg'), '--json')
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert len(lines) == 1
    record = json.loads(lines[0])
    assert set(record) == {'frame', 'width', 'height', 'present', 'H_Key'}
    assert record['present'] == {'right_hand': False, 'left_hand': False, 'pose': True}
    assert (record['width'], record['height']) == (650, 500)
    assert len(record['H_Key']) == 300
    assert not any(record['H_Key'][:168])  # absent hands are zero-filled


def test_hands_solution_and_parts_option(tmp_path):
    proc = run_cli(media.shared('hands/index_up__tfjs_asl_f150.jpg'), '--solution', 'hands',
                   '--parts', 'right_hand,left_hand', '--json')
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)
    assert sum(record['present'].values()) == 1
    assert len(record['H_Key']) == 168


def test_registry_video_gives_one_object_per_frame():
    proc = run_cli(media.registry('sports2d_demo.mp4'), '--solution', 'pose', '--max-frames', '30', '--json')
    assert proc.returncode == 0, proc.stderr
    records = [json.loads(line) for line in proc.stdout.splitlines()]
    assert [r['frame'] for r in records] == list(range(30))
    assert sum(r['present']['pose'] for r in records) >= 25
    assert all(len(r['H_Key']) == 132 for r in records)


def test_nobody_in_the_image_exits_zero_with_every_part_false(tmp_path):
    path = str(tmp_path / 'blank.png')
    cv2.imwrite(path, np.full((240, 320, 3), 255, np.uint8))
    proc = run_cli(path, '--json')
    assert proc.returncode == 0, proc.stderr
    record = json.loads(proc.stdout)
    assert record['present'] == {'right_hand': False, 'left_hand': False, 'pose': False}
    assert not any(record['H_Key'])


def test_missing_file_fails_naming_it(tmp_path):
    missing = str(tmp_path / 'nobody_here.jpg')
    proc = run_cli(missing, '--json')
    assert proc.returncode != 0
    assert 'nobody_here.jpg' in proc.stderr
    assert proc.stdout == ''


def test_unreadable_file_fails_naming_it(tmp_path):
    bad = tmp_path / 'broken.jpg'
    bad.write_bytes(b'\x00not an image')
    proc = run_cli(str(bad), '--json')
    assert proc.returncode != 0
    assert 'broken.jpg' in proc.stderr


def test_unknown_part_fails_naming_it():
    proc = run_cli(media.registry('astronaut.png'), '--parts', 'tail', '--json')
    assert proc.returncode != 0
    assert "'tail'" in proc.stderr
