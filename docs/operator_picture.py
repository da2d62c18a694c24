"""Generates docs/operator.png from registry media only (scikit-image's public-domain astronaut).

Two people side by side (the photo and its mirror image), as the operator publisher sees
them before anyone claims control: both found and tracked with their ids, nobody in
control, so H_Topic carries no one's landmarks. Run from the project root after
``source env.sh`` and ``make setup`` (which fetches the photo): ``python docs/operator_picture.py``.
"""
import os
import sys

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'test'))
import test_operator_media as t  # noqa: E402  (the test's tracker settings and photo loader)
from media import REGISTRY_MEDIA  # noqa: E402

from sk_tracking.people.operator_view import draw_people  # noqa: E402
from sk_tracking.perception.drawing import draw_text_box  # noqa: E402

astronaut = t.load(os.path.join(REGISTRY_MEDIA, 'astronaut.png'), 400)
frame = np.hstack([astronaut, cv2.flip(astronaut, 1)])
clock = [0.0]
tracker = t.make_tracker(clock)
for _ in range(10):
    tracker.process(frame)
    clock[0] += 1 / 30.
out = frame.copy()
draw_people(out, tracker.state)
ids = ', '.join(p.id for p in tracker.state.people)
draw_text_box(out, ['%d people tracked (%s)' % (len(tracker.state.people), ids),
                    'nobody in control: H_Topic carries no one'], origin=(10, out.shape[0]))
cv2.imwrite(os.path.join(ROOT, 'docs', 'operator.png'), out, [cv2.IMWRITE_PNG_COMPRESSION, 9])
print(out.shape, [(p.id, p.is_operator) for p in tracker.state.people])
