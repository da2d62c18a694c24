"""``python -m sk_tracking gestures``: JSON lines of rule gestures, on real media."""

import json
import math
import os

import hand_media
import media
import pytest

from sk_tracking import cli
from sk_tracking.commands import gestures
from sk_tracking.rules.hand import ANGLE_GESTURES, EXTENSION_GESTURES, NO_GESTURE


def run_cli(capsys, *argv):
    status = cli.main(['gestures'] + [str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, [json.loads(line) for line in out.splitlines()], err


@pytest.mark.parametrize('rules', ['hand', 'drone'])
def test_prints_one_object_per_photo_with_the_photos_gestures(capsys, rules):
    folder = os.path.dirname(media.shared(hand_media.FIST))
    status, records, _ = run_cli(capsys, folder, '--rules', rules, '--json')
    assert status == 0
    # The folder's images in name order: fist, index_up, open_palm_two_hands.
    assert [r['frame'] for r in records] == [0, 1, 2]
    assert [h['gesture'] for h in records[0]['hands']] == ['fist']
    assert [h['gesture'] for h in records[1]['hands']] == ['one']
    assert sorted((h['side'], h['gesture']) for h in records[2]['hands']) == [
        ('left_hand', 'five'), ('right_hand', 'five')]
    for record in records:
        for hand in record['hands']:
            assert len(hand['angles']) == 5 and all(0.0 <= a <= 180.0 for a in hand['angles'])


@pytest.mark.slow
def test_registry_video_rules_run_on_real_landmarks(capsys):
    """A fresh clone's media: hands of the Sports2D jumping jack (Holistic finds them via the body)."""
    video = media.registry('sports2d_demo.mp4')
    seen = {}
    for rules, names in (('hand', ANGLE_GESTURES), ('drone', EXTENSION_GESTURES)):
        status, records, _ = run_cli(capsys, video, '--rules', rules, '--solution', 'holistic',
                                     '--max-frames', 30)
        assert status == 0
        assert [r['frame'] for r in records] == list(range(30))
        hands = [h for r in records for h in r['hands']]
        assert len(hands) >= 10, 'Holistic found only %d hands in 30 frames' % len(hands)
        for hand in hands:
            assert hand['side'] in ('right_hand', 'left_hand')
            assert hand['gesture'] in names + (NO_GESTURE,)
            assert len(hand['angles']) == 5 and all(math.isfinite(a) for a in hand['angles'])
        seen[rules] = [h['gesture'] for h in hands]
    # Real hands in motion: the rules name most of them rather than answering "none".
    for rules, names in seen.items():
        named = sum(g != NO_GESTURE for g in names)
        assert named >= len(names) // 2, (rules, names)


def test_missing_path_is_a_user_error(capsys, tmp_path):
    status, records, err = run_cli(capsys, tmp_path / 'nothing.jpg', '--rules', 'hand')
    assert status == 2 and records == []
    assert 'no such file' in err


def test_a_new_rule_set_is_one_dict_entry(capsys, monkeypatch):
    calls = []

    def evaluate(detection):
        calls.append(detection.width)
        return {'custom': detection.width}

    monkeypatch.setitem(gestures.RULE_SETS, 'custom', gestures.RuleSet('hands', ('right_hand',), evaluate, 'x'))
    status, records, _ = run_cli(capsys, media.shared(hand_media.FIST), '--rules', 'custom')
    assert status == 0 and records == [{'frame': 0, 'custom': calls[0]}]
