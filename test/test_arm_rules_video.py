"""The arm manual's pose rules, frame by frame, on labelled real videos they were not tuned on.

The labels (test/data/labels/*.csv, written by eye from frame crops; see each file's
comments) cover the two arm videos of ../shared/media; the registry's jumping-jack video
is checked in test_evaluate_cli.py. Run through ``python -m sk_tracking evaluate``, the
command a user runs on a new person. Measured: arms up/down 84 of 85 frames (0.988), the
jumping jacks 54 of 54.
"""

import json
import os

import media
import pytest

from sk_tracking import cli

LABELS = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data', 'labels')
VIDEOS = [('video/arms_up_down_4s__tfjs_pose_1.mp4', 'arms_up_down_4s.csv'),
          ('video/jumping_jacks_3s__sports2d_crop.mp4', 'jumping_jacks_3s.csv')]
#: Overall per-frame accuracy the rules must reach (the issue's bar), and each class.
OVERALL_MIN, PER_CLASS_MIN = 0.95, 0.90


@pytest.mark.parametrize('video, labels', VIDEOS, ids=[v[1][:-4] for v in VIDEOS])
def test_arm_rules_get_the_labelled_frames_right(video, labels, tmp_path):
    path = media.shared(video)
    code = cli.main(['evaluate', path, '--labels', os.path.join(LABELS, labels), '--rules', 'arm',
                     '--data-dir', str(tmp_path), '--json', 'figures.json'])
    assert code == 0
    summary = json.loads((tmp_path / 'figures.json').read_text())
    assert summary['nobody'] == 0, 'MediaPipe finds the person in every labelled frame'
    assert summary['scored'] >= 50 and summary['accuracy'] >= OVERALL_MIN, summary
    assert set(summary['classes']) == {'NORMAL', 'ALL_HANDS_UP'}
    for name, figures in summary['classes'].items():
        assert figures['accuracy'] >= PER_CLASS_MIN, (name, figures)
