"""Generates docs/operator.png from ../shared/media (Apache-2.0 tfjs-models and BSD-3 Sports2D photos).

Run from the project root after ``source env.sh``: ``python docs/operator_picture.py``.
"""
import os
import sys

import cv2
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, 'test'))
import test_operator_media as t  # noqa: E402  (the test's tracker settings and photo loader)
from media import SHARED_MEDIA  # noqa: E402
from sk_tracking.perception.drawing import draw_landmarks, draw_text_box
from sk_tracking.people.operator_tracking import draw_people
B = os.path.join(SHARED_MEDIA, 'body') + os.sep
up, down = t.load(B + 'arms_up__tfjs_pose1_f60.jpg'), t.load(B + 'arms_down__tfjs_pose1_f10.jpg')
up2, down2 = t.load(B + 'arms_up__sports2d_f54.jpg'), t.load(B + 'arms_down__sports2d_f0.jpg')
frames = [np.hstack([up, down2])] * 45 + [np.hstack([down, up2])] * 20
clock = [0.0]
tr = t.make_tracker(clock)
for f in frames:
    det = tr.process(f); clock[0] += 1 / 30.
a = frames[-1].copy()
draw_landmarks(a, det.landmarks)
draw_people(a, tr.state)
draw_text_box(a, ['operator: %s (claimed with both arms up)' % tr.state.operator_id,
                  'bystander raising both arms: ignored'])
three = cv2.imread(B + 'one_arm_up_wave__tfjs.jpg')
tr2 = t.make_tracker([0.0]); tr2.process(three)
b = three.copy(); draw_people(b, tr2.state); draw_text_box(b, ['nobody in control: 3 people tracked', 'H_Topic carries "nobody"'])
b = cv2.resize(b, (int(b.shape[1] * a.shape[0] / b.shape[0]), a.shape[0]))
out = np.hstack([a, np.full((a.shape[0], 8, 3), 255, np.uint8), b])
out = cv2.resize(out, (1000, int(out.shape[0] * 1000 / out.shape[1])), interpolation=cv2.INTER_AREA)
cv2.imwrite(os.path.join(ROOT, 'docs', 'operator.png'), out, [cv2.IMWRITE_PNG_COMPRESSION, 9])
print(out.shape, tr.state.operator_id, [(p.id, p.is_operator) for p in tr.state.people])
