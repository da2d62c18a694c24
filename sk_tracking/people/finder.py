"""Every person in the frame, found by face and, with the body cue, by body.

People are found by their faces and, with the body cue, by their bodies
(:class:`sk_tracking.people.body_detector.PoseBodyDetector`, which also finds people in
profile, from behind or half hidden); :class:`PeopleFinder` joins the two, so each person
is one :class:`sk_tracking.people.boxes.PersonDetection` with a face box, found or
estimated from the body. Faces: MediaPipe's full-range face detector ships inside the
mediapipe 0.10.21 wheel (``face_detection_full_range_sparse.tflite``, nothing is
downloaded) and, measured on ../shared/media, finds all three people of the three-person
photo and the one person of every single-person photo in 6-25 ms a frame, where
OpenCV's built-in HOG people detector took 110-400 ms and returned seven boxes for the
three people. A face box is then widened to the region the body can reach with raised
or outstretched arms (:func:`sk_tracking.people.boxes.body_region`): that is the crop
MediaPipe runs on. The ids that follow people across frames are
:class:`sk_tracking.people.tracker.PeopleTracker`'s.

Nothing here imports rospy.
"""

from typing import Any, List, Optional

import numpy as np

from sk_tracking.people.boxes import (Box, PeopleError, PersonDetection, centre_distance, head_box, iou,
                                      square_tiles)

#: A face and a body are one person when the face's centre lies within this many face
#: widths of where the body puts the head (registry video: within 1.1).
FACE_ON_BODY_FACES = 1.5
class FacePeopleDetector:
    """Finds people by their faces with MediaPipe's bundled full-range face detector.

    Args:
        min_confidence: lowest face score kept, 0..1.
        full_range: True for the full-range model (faces up to about 5 m), False for the
            short-range one (within about 2 m, faster).

    Raises:
        PeopleError: on a confidence outside [0, 1].
    """

    def __init__(self, min_confidence: float = 0.5, full_range: bool = True):
        if not 0.0 <= float(min_confidence) <= 1.0:
            raise PeopleError('min_confidence must be within [0, 1], got %r' % (min_confidence,))
        import mediapipe as mp  # deferred: about a second to import
        self._model = mp.solutions.face_detection.FaceDetection(
            model_selection=1 if full_range else 0, min_detection_confidence=float(min_confidence))

    def close(self) -> None:
        """Releases MediaPipe's graph."""
        if self._model is not None:
            self._model.close()
            self._model = None

    def detect(self, image_bgr: np.ndarray) -> List[PersonDetection]:
        """Returns a list of :class:`PersonDetection`, best score first.

        The model sees a 192x192 square: a wide frame squeezed into it shrinks faces
        below what it finds (two people side by side at 1226x576 gave none). The frame
        is therefore cut into square tiles of its shorter side, overlapping by half,
        and the faces found in them merged (the best of boxes with IoU above 0.3).
        """
        height, width = image_bgr.shape[:2]
        found = []
        for x0, y0, side in square_tiles(width, height):
            tile = image_bgr[y0:y0 + side, x0:x0 + side]
            found.extend(self._detect_tile(tile, x0, y0))
        kept: List[PersonDetection] = []
        for det in sorted(found, key=lambda d: -d.score):
            if all(iou(det.face, k.face) <= 0.3 for k in kept):
                kept.append(det)
        return kept

    def _detect_tile(self, tile, x_offset, y_offset):
        import cv2
        height, width = tile.shape[:2]
        rgb = cv2.cvtColor(tile, cv2.COLOR_BGR2RGB)
        rgb.flags.writeable = False
        results = self._model.process(rgb)
        found = []
        for det in results.detections or []:
            rel = det.location_data.relative_bounding_box
            x0 = max(0.0, rel.xmin * width)
            y0 = max(0.0, rel.ymin * height)
            x1 = min(float(width), (rel.xmin + rel.width) * width)
            y1 = min(float(height), (rel.ymin + rel.height) * height)
            if x1 - x0 < 2 or y1 - y0 < 2:
                continue  # a sliver at the tile's edge: the neighbouring tile holds the face
            found.append(PersonDetection(Box(x0 + x_offset, y0 + y_offset, x1 - x0, y1 - y0),
                                         float(det.score[0])))
        return found


def join_faces_and_bodies(faces: List[PersonDetection], bodies: List[Any],
                          max_faces: float = FACE_ON_BODY_FACES) -> List[PersonDetection]:
    """One :class:`PersonDetection` per person from face and body detections.

    Each body takes the nearest free face within ``max_faces`` face widths of where it
    puts the head (:func:`head_box`); a body without a
    face gets that head box as its face, a face without a body stays a face-only person.

    Args:
        faces: list of :class:`PersonDetection` (face only).
        bodies: list of :class:`sk_tracking.people.body_detector.BodyDetection`.

    Returns:
        The people, best score first.
    """
    heads = [head_box(b) for b in bodies]
    pairs = []
    for bi, head in enumerate(heads):
        for fi, face in enumerate(faces):
            dist = centre_distance(head, face.face) / max(face.face.w, 1.0)
            if dist <= max_faces:
                pairs.append((dist, bi, fi))
    used_bodies, used_faces, people = set(), set(), []
    for _, bi, fi in sorted(pairs):
        if bi in used_bodies or fi in used_faces:
            continue
        used_bodies.add(bi)
        used_faces.add(fi)
        people.append(PersonDetection(faces[fi].face, max(faces[fi].score, bodies[bi].score), bodies[bi].body))
    people += [PersonDetection(heads[bi], b.score, b.body, False) for bi, b in enumerate(bodies)
               if bi not in used_bodies]
    people += [f for fi, f in enumerate(faces) if fi not in used_faces]
    return sorted(people, key=lambda p: -p.score)


class PeopleFinder:
    """Finds people by face and, when given a body detector, by body too.

    Args:
        face_detector: a :class:`FacePeopleDetector` (``detect``, ``close``).
        body_detector: a :class:`sk_tracking.people.body_detector.PoseBodyDetector`, or
            None for faces only.
    """

    def __init__(self, face_detector: Any, body_detector: Optional[Any] = None):
        self.face_detector = face_detector
        self.body_detector = body_detector

    def close(self) -> None:
        """Releases both models."""
        self.face_detector.close()
        if self.body_detector is not None:
            self.body_detector.close()

    def detect(self, image_bgr: np.ndarray) -> List[PersonDetection]:
        """Returns a list of :class:`PersonDetection`, best score first."""
        faces = self.face_detector.detect(image_bgr)
        if self.body_detector is None:
            return faces
        return join_faces_and_bodies(faces, self.body_detector.detect(image_bgr))
