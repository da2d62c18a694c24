"""One frame in, the operator's landmarks out: people tracking, claims and crops together.

:class:`OperatorTracker` has the ``process(image) -> Detection`` shape of
:class:`sk_tracking.perception.landmark_detector.LandmarkDetector`, so the ordinary
:class:`sk_tracking.perception.pipeline.LandmarkPipeline` drives it unchanged. Per frame it

1. finds every person by face and body (:class:`sk_tracking.people.finder.PeopleFinder`)
   and updates the tracks (:class:`sk_tracking.people.tracker.PeopleTracker`);
2. runs MediaPipe on *one* crop only, so the cost stays bounded whatever the number of
   people: the operator's body region while someone holds control (their landmarks,
   mapped back to full-frame coordinates, are the returned Detection), otherwise one
   candidate's region per frame in turn, to look for the claim gesture;
3. feeds the arbiter (:class:`sk_tracking.people.arbiter.OperatorArbiter`).

Inside a crop the other people's faces are painted over first, and landmarks whose
nose does not lie on the person's own face are discarded: MediaPipe's pose detector
starts from a face, so a neighbour reaching into the crop is never taken for the person.
While nobody holds control the returned Detection has every part absent ("nobody").
The tracker with real models is built by :mod:`sk_tracking.people.operator_factory`; the
people are drawn by :mod:`sk_tracking.people.operator_view`.
"""

import collections
import time
from typing import Any, Callable, Dict, List, Optional

import numpy as np

from sk_tracking.people.arbiter import Event, OperatorArbiter
from sk_tracking.people.boxes import Box, body_region
from sk_tracking.people.tracker import PeopleTracker
from sk_tracking.perception.landmark_detector import Detection
from sk_tracking.perception.landmarks import Pose

#: Other people's faces are painted over with this margin (in face sizes) and colour.
FACE_MASK_MARGIN = 0.25
FACE_MASK_BGR = (127, 127, 127)
#: The nose of a person's landmarks must lie in their face box widened by this much.
NOSE_MARGIN_FACES = 0.5

PersonState = collections.namedtuple('PersonState', [
    'id', 'face', 'body', 'visible', 'is_operator', 'first_seen_s', 'score', 'claim_progress'])
PersonState.__doc__ = """One tracked person in one frame (what the people topic carries).

Attributes:
    id: track id. face, body: :class:`sk_tracking.people.boxes.Box` in pixels.
    visible: detected in this frame (False: coasting within the track timeout).
    is_operator: holds control. first_seen_s: clock seconds when the track began.
    score: face score.
    claim_progress: 0..1 of the claim gesture's hold.
"""

FrameState = collections.namedtuple('FrameState', ['people', 'operator_id', 'events', 'checked_id',
                                                   'people_s', 'landmarks_s', 'poses'], defaults=({},))
FrameState.__doc__ = """What :meth:`OperatorTracker.process` decided for the latest frame.

Attributes:
    people: list of :class:`PersonState`. operator_id: track id or "" for nobody.
    events: :class:`sk_tracking.people.arbiter.Event` list of this frame.
    checked_id: whose crop MediaPipe ran on ("" for none).
    people_s, landmarks_s: seconds spent finding faces and landmarks.
    poses: dict track id -> (33, 4) full-frame pose landmarks of the person MediaPipe
        ran on this frame and found (the operator, or the candidate checked), else empty.
"""


def map_to_frame(landmarks: Dict[str, Optional[np.ndarray]], region: Box, width: int,
                 height: int) -> Dict[str, Optional[np.ndarray]]:
    """Maps crop-normalised landmarks back to full-frame normalised coordinates.

    Args:
        landmarks: dict part -> (n, 4) array normalised to the crop, or None.
        region: the crop :class:`Box` in pixels.
        width, height: full image size in pixels.

    Returns:
        A new dict of the same parts; z is rescaled with x (MediaPipe scales z like x).
    """
    out: Dict[str, Optional[np.ndarray]] = {}
    for part, arr in landmarks.items():
        if arr is None:
            out[part] = None
            continue
        mapped = np.array(arr, dtype=np.float64, copy=True)
        mapped[:, 0] = (arr[:, 0] * region.w + region.x) / width
        mapped[:, 1] = (arr[:, 1] * region.h + region.y) / height
        mapped[:, 2] = arr[:, 2] * region.w / width
        out[part] = mapped
    return out


def nose_on_face(pose: Optional[np.ndarray], face: Box, width: int, height: int) -> bool:
    """True when a full-frame pose's nose lies on ``face`` (widened by NOSE_MARGIN_FACES)."""
    if pose is None:
        return False
    nx, ny = pose[Pose.NOSE, 0] * width, pose[Pose.NOSE, 1] * height
    mx, my = NOSE_MARGIN_FACES * face.w, NOSE_MARGIN_FACES * face.h
    return face.x - mx <= nx <= face.x + face.w + mx and face.y - my <= ny <= face.y + face.h + my


def masked_crop(image: np.ndarray, region: Box, other_faces: List[Box]) -> np.ndarray:
    """The region of ``image`` with ``other_faces`` painted over (a copy)."""
    import cv2
    crop = image[region.y:region.y + region.h, region.x:region.x + region.w].copy()
    for face in other_faces:
        mx, my = FACE_MASK_MARGIN * face.w, FACE_MASK_MARGIN * face.h
        p0 = (int(face.x - mx - region.x), int(face.y - my - region.y))
        p1 = (int(face.x + face.w + mx - region.x), int(face.y + face.h + my - region.y))
        cv2.rectangle(crop, p0, p1, FACE_MASK_BGR, -1)
    return crop


class OperatorTracker:
    """Tracks people, arbitrates control and returns the operator's landmarks.

    Args:
        people_detector: a :class:`sk_tracking.people.finder.PeopleFinder` (faces, and bodies
            with the body cue) or a :class:`sk_tracking.people.finder.FacePeopleDetector`:
            anything with ``detect(image) -> [PersonDetection]`` and ``close()``.
        tracker: a :class:`sk_tracking.people.tracker.PeopleTracker`.
        arbiter: a :class:`sk_tracking.people.arbiter.OperatorArbiter`.
        operator_detector_factory: callable () -> LandmarkDetector for the operator's
            crop (tracking mode); called again whenever the operator changes, so no
            tracking state carries over from one person to the next.
        candidate_detector: a LandmarkDetector with pose, in static image mode, for the
            crops checked for the claim gesture.
        clock: callable -> seconds (ROS time in the node).
    """

    def __init__(self, people_detector: Any, tracker: PeopleTracker, arbiter: OperatorArbiter,
                 operator_detector_factory: Callable[[], Any], candidate_detector: Any,
                 clock: Callable[[], float] = time.monotonic):
        self.people_detector = people_detector
        self.tracker = tracker
        self.arbiter = arbiter
        self._factory = operator_detector_factory
        self._operator_detector = operator_detector_factory()
        self._operator_detector_for = None
        self.candidate_detector = candidate_detector
        self.layout = self._operator_detector.layout
        self.clock = clock
        self._turn = 0
        self._world = None
        self.state = FrameState([], '', [], '', 0.0, 0.0)

    def close(self) -> None:
        """Releases every MediaPipe graph."""
        for model in (self.people_detector, self._operator_detector, self.candidate_detector):
            model.close()

    def process(self, image_bgr: np.ndarray) -> Detection:
        """Processes one BGR frame; returns the operator's full-frame Detection.

        Every part is absent when nobody holds control or the operator is not found. The
        world landmarks (metres) are the operator's, as MediaPipe gave them for the crop.
        """
        now_s = self.clock()
        height, width = image_bgr.shape[:2]
        t0 = time.perf_counter()
        detections = self.people_detector.detect(image_bgr)
        tracks = self.tracker.update(detections, now_s)
        people_s = time.perf_counter() - t0
        events: List[Event] = []
        landmarks = {part: None for part in self.layout.parts}
        world = None
        checked = ''
        poses = {}
        t1 = time.perf_counter()
        operator = self.tracker.get(self.arbiter.operator_id) if self.arbiter.operator_id else None
        if operator is not None:
            # The operator's crop is searched even when their face was missed in this frame
            # (motion blur, a turned head): a pose found there keeps the track alive.
            checked = operator.id
            found = self._landmarks(self._detector_for(operator.id), image_bgr, operator, tracks)
            if found is not None:
                landmarks, world = found, self._world
                poses[operator.id] = found.get('pose')
            self._record(events, self.arbiter.observe(operator.id, found.get('pose') if found else None, now_s))
        elif tracks:
            candidate = tracks[self._turn % len(tracks)]
            self._turn += 1
            checked = candidate.id
            found = self._landmarks(self.candidate_detector, image_bgr, candidate, tracks)
            if found is not None:
                poses[candidate.id] = found.get('pose')
            self._record(events, self.arbiter.observe(candidate.id, found.get('pose') if found else None, now_s))
        tracks = self.tracker.tracks
        self._record(events, self.arbiter.update([t.id for t in tracks if t.visible], now_s,
                                                 [t.id for t in tracks]))
        if not self.arbiter.operator_id:
            landmarks = {part: None for part in self.layout.parts}  # nobody in control: nobody's landmarks
            world = None
        landmarks_s = time.perf_counter() - t1
        operator_id = self.arbiter.operator_id or ''
        people = [PersonState(t.id, t.face, body_region(t.face, width, height), t.visible,
                              t.id == operator_id, t.first_seen_s, t.score,
                              self.arbiter.claim_progress(t.id, now_s)) for t in tracks]
        known = {t.id for t in tracks}
        poses = {i: p for i, p in poses.items() if p is not None and i in known}
        self.state = FrameState(people, operator_id, events, checked, people_s, landmarks_s, poses)
        return Detection(landmarks, width, height, people_s + landmarks_s, world)

    @staticmethod
    def _record(events: List[Event], event: Optional[Event]) -> None:
        if event is not None:
            events.append(event)

    def _detector_for(self, operator_id):
        if self._operator_detector_for not in (None, operator_id):
            self._operator_detector.close()
            self._operator_detector = self._factory()
        self._operator_detector_for = operator_id
        return self._operator_detector

    def _landmarks(self, detector, image, person, tracks):
        """The person's landmarks in full-frame coordinates, or None when not theirs.

        A person whose face was not detected in this frame but whose pose is found on
        their last face position is confirmed to the tracker, the face moved to the nose.
        """
        height, width = image.shape[:2]
        region = body_region(person.face, width, height)
        others = [t.face for t in tracks if t.id != person.id and t.visible]
        crop = masked_crop(image, region, others)
        detection = detector.process(crop)
        found = map_to_frame(detection.landmarks, region, width, height)
        # World landmarks are metres about the person: the crop does not change them.
        self._world = detection.world_landmarks
        pose = found.get('pose')
        if pose is None or not nose_on_face(pose, person.face, width, height):
            return None
        if not person.visible:
            f = person.face
            nx, ny = pose[Pose.NOSE, 0] * width, pose[Pose.NOSE, 1] * height
            self.tracker.confirm(person.id, Box(nx - f.w / 2.0, ny - f.h / 2.0, f.w, f.h), self.clock())
        return found
