"""The operator tracker's people drawn on a frame: body boxes, ids, who holds control, claims."""

import cv2
import numpy as np

from sk_tracking.people.operator_tracking import FrameState

#: BGR colours of the operator, a bystander and someone out of view.
OPERATOR_BGR = (60, 200, 60)
BYSTANDER_BGR = (0, 165, 255)
OUT_OF_VIEW_BGR = (160, 160, 160)


def draw_people(image: np.ndarray, state: FrameState) -> None:
    """Draws every tracked person's body box and id, the operator's in green.

    Args:
        image: BGR image, drawn on in place.
        state: a :class:`FrameState`.
    """
    for person in state.people:
        if person.is_operator:
            colour, label = OPERATOR_BGR, '%s OPERATOR' % person.id
        else:
            colour, label = BYSTANDER_BGR, '%s bystander' % person.id
            if not state.operator_id:
                label = '%s no control' % person.id
        if not person.visible:
            colour, label = OUT_OF_VIEW_BGR, '%s (out of view)' % person.id
        b = person.body
        thick = 3 if person.is_operator else 2
        cv2.rectangle(image, (int(b.x), int(b.y)), (int(b.x + b.w - 1), int(b.y + b.h - 1)), colour, thick)
        f = person.face
        cv2.rectangle(image, (int(f.x), int(f.y)), (int(f.x + f.w), int(f.y + f.h)), colour, 1)
        scale = max(0.5, min(1.2, image.shape[1] / 1000.0))
        (tw, th), _ = cv2.getTextSize(label, cv2.FONT_HERSHEY_SIMPLEX, scale, 2)
        ty = int(max(th + 4, f.y - 6))
        tx = int(min(max(0, f.x), image.shape[1] - tw - 2))
        cv2.rectangle(image, (tx - 2, ty - th - 4), (tx + tw + 2, ty + 4), colour, -1)
        cv2.putText(image, label, (tx, ty), cv2.FONT_HERSHEY_SIMPLEX, scale, (0, 0, 0), 2, cv2.LINE_AA)
        if person.claim_progress > 0:
            y = int(f.y + f.h + 6)
            cv2.rectangle(image, (int(f.x), y), (int(f.x + f.w * person.claim_progress), y + 6), OPERATOR_BGR, -1)
