"""The ``people`` bench section: the same frames for both sides, ratios from the same run."""

import cv2
import pytest
from media import registry

from sk_tracking.bench.people import measure, people_frames, report_lines


def test_frames_have_the_same_size_for_every_count():
    photo = cv2.imread(registry('astronaut.png'))
    frames = people_frames(photo)
    assert {f.shape for f in frames.values()} == {(400, 1200, 3)}


def test_measure_finds_the_people_and_reports_ratios():
    photo = cv2.imread(registry('astronaut.png'))
    result = measure(photo, repeats=2, counts=(2,), warmup=1)
    (row,) = result['rows']
    assert row['people_found'] == 2
    assert row['nobody_ratio'] == pytest.approx(row['nobody_ms']['median'] / row['single_ms']['median'])
    md, txt = report_lines(result, lambda v, d=1: '%.*f' % (d, v))
    assert '| 2 | 2 | 1200x400 |' in '\n'.join(md) and '2 people' in txt
