"""On real pixels: normalised features survive a shift and a scale of the person; raw ones do not.

Each labelled photo is shrunk to 75% and moved by a fifth of the frame (the person further
away and elsewhere), and MediaPipe runs on both versions.
"""

import body_samples
import cv2
import numpy as np
import pytest
from media import SHARED_MEDIA, shared

from sk_tracking.learning.features import NormalisedFeatures, RawFeatures

#: Face, shoulders, elbows, wrists and hips: the landmarks MediaPipe places steadily.
#: The finger points (17-22) on a small person move by more than the pose does.
STEADY = list(range(0, 17)) + [23, 24]


def mean_xy_change(transformer, a, b):
    fa = transformer.transform(a[None]).reshape(-1, 4)[STEADY, :2]
    fb = transformer.transform(b[None]).reshape(-1, 4)[STEADY, :2]
    return float(np.abs(fa - fb).mean())


@pytest.mark.parametrize('label', body_samples.CLASSES)
def test_normalised_features_survive_moving_the_person_where_raw_ones_do_not(label):
    shared('body')
    paths = [p for l, p in body_samples.photo_paths(SHARED_MEDIA) if l == label]
    assert paths, 'no %s photo' % label
    for path in paths:
        image = cv2.imread(path)
        original = body_samples.pose_row(image)
        moved = body_samples.pose_row(body_samples.moved_person(image, 0.75, (0.2, 0.2)))
        assert original is not None and moved is not None, path
        raw = RawFeatures(parts=('pose',)).fit(original[None])
        norm = NormalisedFeatures(parts=('pose',)).fit(original[None])
        raw_change = mean_xy_change(raw, original, moved)
        norm_change = mean_xy_change(norm, original, moved)
        # Raw: the shift alone is 0.2 of the frame. Normalised: MediaPipe's own noise.
        assert raw_change > 0.08, (path, raw_change)
        assert norm_change < 0.05, (path, norm_change)
        assert norm_change < raw_change / 3, (path, raw_change, norm_change)
