"""Every person in the frame, each with a track id that stays with them across frames.

People are found by their faces and, with the body cue, by their bodies
(:class:`sk_tracking.people.body_detector.PoseBodyDetector`, which also finds people in
profile, from behind or half hidden); :class:`PeopleFinder` joins the two, so each person
is one :class:`PersonDetection` with a face box, found or estimated from the body. Faces:
MediaPipe's full-range face detector ships inside the
mediapipe 0.10.21 wheel (``face_detection_full_range_sparse.tflite``, nothing is
downloaded) and, measured on ../shared/media, finds all three people of the three-person
photo and the one person of every single-person photo in 6-25 ms a frame, where
OpenCV's built-in HOG people detector took 110-400 ms and returned seven boxes for the
three people. A face box is then widened to the region the body can reach with raised
or outstretched arms (:func:`body_region`): that is the crop MediaPipe runs on.

:class:`PeopleTracker` keeps ids stable with greedy IoU matching of face boxes (each
moved on by the track's velocity, a constant-velocity motion model), falling back to
centroid distance (in face widths, a gate that widens the longer a track was unseen) for
a head that moved further than its own size, and forgets a track unseen for
``track_timeout_s``.

Nothing here imports rospy; times are plain seconds from whatever clock the caller uses
(ROS time in the node, so a replay in video time behaves as it does live).
"""

import collections

import numpy as np

from sk_tracking.core.errors import ConfigurationError

#: Body region around a face, in face widths (x) and face heights (y) from the face box.
#: Wide enough for outstretched forearms, high enough for wrists above the head.
BODY_HALF_WIDTH_FACES = 3.0
BODY_ABOVE_FACES = 2.5
BODY_BELOW_FACES = 9.0

Box = collections.namedtuple('Box', ['x', 'y', 'w', 'h'])
Box.__doc__ = """An axis-aligned box in pixels: top-left corner x, y and size w, h."""

PersonDetection = collections.namedtuple('PersonDetection', ['face', 'score', 'body', 'face_found'],
                                         defaults=(None, True))
PersonDetection.__doc__ = """One person found in a frame.

Attributes:
    face: the face :class:`Box` (pixels): the face detector's, or where the body
        detector puts the head when no face was found.
    score: the best detector score (0..1).
    body: the whole body's :class:`Box` (pixels) when the body detector found it, else None.
    face_found: False when the face box is only where the body puts the head.
"""

#: A face and a body are one person when the face's centre lies within this many face
#: widths of where the body puts the head (registry video: within 1.1).
FACE_ON_BODY_FACES = 1.5
#: Head on the upper body's axis: this fraction of the shoulder -> upper-circle radius
#: above the shoulders, a face this many radii wide (registry video: 0.24-0.36, 0.27-0.45).
HEAD_ALONG_UPPER = 0.30
FACE_PER_UPPER = 0.33


class PeopleError(ConfigurationError):
    """A bad tracker or detector setting; the message names it."""


def iou(a, b):
    """Intersection over union of two :class:`Box` values (0 when they do not overlap)."""
    ix = max(0.0, min(a.x + a.w, b.x + b.w) - max(a.x, b.x))
    iy = max(0.0, min(a.y + a.h, b.y + b.h) - max(a.y, b.y))
    inter = ix * iy
    union = a.w * a.h + b.w * b.h - inter
    return inter / union if union > 0 else 0.0


def body_region(face, width, height):
    """The crop, clipped to the image, in which a person's arms and torso lie.

    Args:
        face: the face :class:`Box` in pixels.
        width, height: image size in pixels.

    Returns:
        A :class:`Box` of integer pixels with w, h >= 1.
    """
    cx = face.x + face.w / 2.0
    x0 = int(max(0, np.floor(cx - BODY_HALF_WIDTH_FACES * face.w)))
    x1 = int(min(width, np.ceil(cx + BODY_HALF_WIDTH_FACES * face.w)))
    y0 = int(max(0, np.floor(face.y - BODY_ABOVE_FACES * face.h)))
    y1 = int(min(height, np.ceil(face.y + BODY_BELOW_FACES * face.h)))
    x0 = min(x0, width - 1)
    y0 = min(y0, height - 1)
    return Box(x0, y0, max(1, x1 - x0), max(1, y1 - y0))


class FacePeopleDetector:
    """Finds people by their faces with MediaPipe's bundled full-range face detector.

    Args:
        min_confidence: lowest face score kept, 0..1.
        full_range: True for the full-range model (faces up to about 5 m), False for the
            short-range one (within about 2 m, faster).

    Raises:
        PeopleError: on a confidence outside [0, 1].
    """

    def __init__(self, min_confidence=0.5, full_range=True):
        if not 0.0 <= float(min_confidence) <= 1.0:
            raise PeopleError('min_confidence must be within [0, 1], got %r' % (min_confidence,))
        import mediapipe as mp  # deferred: about a second to import
        self._model = mp.solutions.face_detection.FaceDetection(
            model_selection=1 if full_range else 0, min_detection_confidence=float(min_confidence))

    def close(self):
        """Releases MediaPipe's graph."""
        if self._model is not None:
            self._model.close()
            self._model = None

    def detect(self, image_bgr):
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
        kept = []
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


def head_box(detection):
    """Where the face of a body detection (:class:`sk_tracking.people.body_detector.BodyDetection`:
    its keypoints in pixels) lies: a square :class:`Box` in pixels."""
    shoulders, upper = detection.keypoints[2], detection.keypoints[3]
    radius = float(np.hypot(*(upper - shoulders)))
    centre = shoulders + HEAD_ALONG_UPPER * (upper - shoulders)
    side = max(2.0, FACE_PER_UPPER * radius)
    return Box(float(centre[0] - side / 2.0), float(centre[1] - side / 2.0), side, side)


def join_faces_and_bodies(faces, bodies, max_faces=FACE_ON_BODY_FACES):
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
            dist = np.hypot(_cx(head) - _cx(face.face), _cy(head) - _cy(face.face)) / max(face.face.w, 1.0)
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

    def __init__(self, face_detector, body_detector=None):
        self.face_detector = face_detector
        self.body_detector = body_detector

    def close(self):
        """Releases both models."""
        self.face_detector.close()
        if self.body_detector is not None:
            self.body_detector.close()

    def detect(self, image_bgr):
        """Returns a list of :class:`PersonDetection`, best score first."""
        faces = self.face_detector.detect(image_bgr)
        if self.body_detector is None:
            return faces
        return join_faces_and_bodies(faces, self.body_detector.detect(image_bgr))


def square_tiles(width, height):
    """Square tiles (x, y, side) of the shorter side covering an image, overlapping by half."""
    side = min(width, height)
    long_px = max(width, height)
    starts = list(range(0, long_px - side + 1, max(1, side // 2)))
    if starts[-1] != long_px - side:
        starts.append(long_px - side)
    if width >= height:
        return [(x, 0, side) for x in starts]
    return [(0, y, side) for y in starts]


class Track:
    """One tracked person.

    Attributes:
        id: stable track id (the tracker's ``new_id``: never reused).
        face: the last matched face :class:`Box` (found, or estimated from the body).
        body: the last matched body :class:`Box`, or None (never seen by the body cue).
        score: the last detection score.
        velocity: (vx, vy) of the face's centre in pixels per second (smoothed).
        first_seen_s, last_seen_s: clock seconds of the first and the latest match.
        visible: matched in the latest frame.
    """

    def __init__(self, track_id, detection, now_s):
        self.id = track_id
        self.face = detection.face
        self.body = detection.body
        self.score = detection.score
        self.velocity = (0.0, 0.0)
        self.first_seen_s = now_s
        self.last_seen_s = now_s
        self.visible = True

    def seen_s(self, now_s):
        """Seconds since this person was first seen."""
        return max(0.0, now_s - self.first_seen_s)

    def predicted(self, now_s, horizon_s):
        """The face and body boxes moved on by the velocity to ``now_s`` (at most ``horizon_s`` ahead).

        Returns:
            (face, body): :class:`Box` values; body is None for a track never seen by the body cue.
        """
        dt = min(max(0.0, now_s - self.last_seen_s), horizon_s)
        dx, dy = self.velocity[0] * dt, self.velocity[1] * dt
        return _shifted(self.face, dx, dy), (None if self.body is None else _shifted(self.body, dx, dy))

    def __repr__(self):
        return 'Track(%s, face=%s, visible=%s)' % (self.id, tuple(int(v) for v in self.face), self.visible)


class PeopleTracker:
    """Gives each detected person a stable id across frames.

    Association is greedy, each track's boxes first moved on by its velocity: pairs whose
    face boxes (found or estimated from the body) overlap by ``min_iou`` or more rank
    first, by overlap; then pairs whose face centres lie within ``max_jump_faces`` face
    widths, or whose body centres within ``max_jump_bodies`` body sizes (a person in
    fast motion, a flip, whose head estimate jumps), nearer first. Both gates widen by
    ``gate_growth_per_s`` (a fraction of themselves) for every second the track went
    unseen: someone out of sight for a while may have moved further. Body boxes are not
    compared by overlap: they are as tall as the person, so the boxes of two people side
    by side overlap as much as one person's in two frames.

    Args:
        max_people: at most this many tracks at a time; extra detections (smallest
            faces, i.e. furthest away, first) are ignored.
        track_timeout_s: a track unmatched this long is dropped (> 0).
        min_iou: lowest face-box IoU that counts as the same person.
        max_jump_faces: without overlap, a detection whose centre lies within this many
            face widths of a track's (predicted) centre still continues it.
        max_jump_bodies: the same in body sizes (the body box's side), between bodies.
        gate_growth_per_s: how much both gates widen per second unseen (>= 0).
        velocity_smoothing: weight of the newest velocity measurement, in (0, 1]; the
            face's size is smoothed with the same weight, so one bad box (a face
            estimated from a body in mid-flip) does not shrink the gate to nothing.
        max_speed_faces_per_s: velocities are clipped to this many face widths a second.
        min_new_body_score: a person found by the body cue alone starts a new track only
            with this score or more (a track, once started, continues on any detection
            the body detector kept): weak bodies are mostly a second, smaller box on
            someone already tracked (registry video: 0.52-0.67 on the man in mid-flip,
            where real people start at 0.82 and more).
        new_id: callable () -> a new track id, never one it gave before
            (:class:`sk_tracking.people.hri.BodyIds` in the node: unique across runs);
            None: ``b1``, ``b2``, ... (unique within this tracker only).

    Raises:
        PeopleError: naming a bad setting.
    """

    def __init__(self, max_people=3, track_timeout_s=1.0, min_iou=0.2, max_jump_faces=1.5, max_jump_bodies=0.25,
                 gate_growth_per_s=1.0, velocity_smoothing=0.5, max_speed_faces_per_s=20.0,
                 min_new_body_score=0.7, new_id=None):
        if int(max_people) != max_people or max_people < 1:
            raise PeopleError('max_people must be a whole number >= 1, got %r' % (max_people,))
        if not track_timeout_s > 0:
            raise PeopleError('track_timeout_s must be > 0, got %r' % (track_timeout_s,))
        if not gate_growth_per_s >= 0:
            raise PeopleError('gate_growth_per_s must be >= 0, got %r' % (gate_growth_per_s,))
        if not 0 < velocity_smoothing <= 1:
            raise PeopleError('velocity_smoothing must be within (0, 1], got %r' % (velocity_smoothing,))
        self.max_people = int(max_people)
        self.track_timeout_s = float(track_timeout_s)
        self.min_iou = float(min_iou)
        self.max_jump_faces = float(max_jump_faces)
        self.max_jump_bodies = float(max_jump_bodies)
        self.gate_growth_per_s = float(gate_growth_per_s)
        self.velocity_smoothing = float(velocity_smoothing)
        self.max_speed_faces_per_s = float(max_speed_faces_per_s)
        self.min_new_body_score = float(min_new_body_score)
        self._tracks = []
        self._next_id = 1
        self._new_id = new_id if new_id is not None else self._counted_id

    def _counted_id(self):
        track_id = 'b%d' % self._next_id
        self._next_id += 1
        return track_id

    @property
    def tracks(self):
        """Current tracks (visible or coasting within their timeout), oldest first."""
        return list(self._tracks)

    def get(self, track_id):
        """The track with this id, or None."""
        for track in self._tracks:
            if track.id == track_id:
                return track
        return None

    def confirm(self, track_id, face, now_s):
        """Marks a track seen by other means (its pose) in a frame where no face matched it.

        Args:
            track_id: an existing track's id (unknown ids are ignored).
            face: the face :class:`Box` estimated from the pose.
            now_s: the frame's time in seconds.
        """
        track = self.get(track_id)
        if track is not None:
            self._move(track, face, now_s)
            track.visible = True

    def _move(self, track, face, now_s):
        dt = now_s - track.last_seen_s
        if dt > 0:
            limit = self.max_speed_faces_per_s * max(face.w, 1.0)
            measured = [float(np.clip(d / dt, -limit, limit))
                        for d in (_cx(face) - _cx(track.face), _cy(face) - _cy(track.face))]
            a = self.velocity_smoothing
            track.velocity = tuple(a * m + (1.0 - a) * v for m, v in zip(measured, track.velocity))
        a = self.velocity_smoothing
        w = a * face.w + (1.0 - a) * track.face.w
        h = a * face.h + (1.0 - a) * track.face.h
        if track.body is not None:  # a body not seen this time moves with the face
            track.body = _shifted(track.body, _cx(face) - _cx(track.face), _cy(face) - _cy(track.face))
        track.face = Box(_cx(face) - w / 2.0, _cy(face) - h / 2.0, w, h)
        track.last_seen_s = now_s

    def update(self, detections, now_s):
        """Matches one frame's detections to the tracks.

        Args:
            detections: list of :class:`PersonDetection`.
            now_s: the frame's time in seconds.

        Returns:
            The current tracks (see :attr:`tracks`).
        """
        pairs = []
        for ti, track in enumerate(self._tracks):
            face, body = track.predicted(now_s, self.track_timeout_s)
            widen = 1.0 + self.gate_growth_per_s * max(0.0, now_s - track.last_seen_s)
            for di, det in enumerate(detections):
                overlap = iou(face, det.face)
                if overlap >= self.min_iou:
                    pairs.append((overlap, ti, di))
                    continue
                # Distances in units of their gate: <= 1 continues the track.
                near = _distance(face, det.face) / (self.max_jump_faces * max(track.face.w, 1.0) * widen)
                if body is not None and det.body is not None:
                    near = min(near, _distance(body, det.body) / (self.max_jump_bodies * max(body.w, 1.0) * widen))
                if near <= 1.0:
                    # Ranked below every overlapping pair, nearer first.
                    pairs.append((-near, ti, di))
        used_tracks, used_dets = set(), set()
        for track in self._tracks:
            track.visible = False
        for _, ti, di in sorted(pairs, reverse=True):
            if ti in used_tracks or di in used_dets:
                continue
            used_tracks.add(ti)
            used_dets.add(di)
            track, det = self._tracks[ti], detections[di]
            self._move(track, det.face, now_s)
            track.score, track.visible = det.score, True
            if det.body is not None:
                track.body = det.body
        self._tracks = [t for t in self._tracks if t.visible or now_s - t.last_seen_s <= self.track_timeout_s]
        unmatched = [d for di, d in enumerate(detections) if di not in used_dets
                     and (d.face_found or d.score >= self.min_new_body_score)]
        for det in sorted(unmatched, key=lambda d: -d.face.w * d.face.h):
            if len(self._tracks) >= self.max_people:
                break
            self._tracks.append(Track(self._new_id(), det, now_s))
        return self.tracks


def _shifted(box, dx, dy):
    return Box(box.x + dx, box.y + dy, box.w, box.h)


def _distance(a, b):
    return float(np.hypot(_cx(a) - _cx(b), _cy(a) - _cy(b)))


def _cx(box):
    return box.x + box.w / 2.0


def _cy(box):
    return box.y + box.h / 2.0
