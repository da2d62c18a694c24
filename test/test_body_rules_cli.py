"""The body rule sets of ``python -m sk_tracking gestures --rules posture|fall|arm|rccar --json``."""

import json
import subprocess
import sys

import pytest
from media import shared


pytestmark = pytest.mark.system  # starts programs (ROS, Xvfb, commands): make test only, not make test-fast


def run(path, rules):
    out = subprocess.run([sys.executable, '-m', 'sk_tracking', 'gestures', path, '--rules', rules, '--json'],
                         capture_output=True, text=True, timeout=120, check=True).stdout
    return [json.loads(line) for line in out.splitlines()]


@pytest.mark.parametrize('rules, expected', [('arm', 'ALL_HANDS_UP'), ('posture', ''), ('fall', False)])
def test_arms_up_photo(rules, expected):
    records = run(shared('body/arms_up__tfjs_pose1_f60.jpg'), rules)
    assert records == [{'frame': 0, rules: expected}]


def test_rccar_on_arms_down_photo():
    assert run(shared('body/arms_down__sports2d_f0.jpg'), 'rccar') == [{'frame': 0, 'rccar': '0,0'}]
