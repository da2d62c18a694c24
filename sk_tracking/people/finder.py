"""Every person in the frame, each with a track id that stays with them across frames.

People are found by their faces: MediaPipe's full-range face detector ships inside the
mediapipe 0.10.21 wheel (``face_detection_full_range_sparse.tflite``, nothing is
downloaded) and, measured on ../shared/media, finds all three people of the three-person
photo and the one person of every single-person photo in 6-25 ms a frame, where
OpenCV's built-in HOG people detector took 110-400 ms and returned seven boxes for the
three people. A face box is then widened to the region the body can reach with raised
or outstretched arms (:func:`body_region`): that is the crop MediaPipe runs on.

:class:`PeopleTracker` keeps ids stable with greedy IoU matching of face boxes, falling
back to centroid distance (in face widths) for a head that moved further than its own
size between two frames, and forgets a track unseen for ``track_timeout_s``.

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

PersonDetection = collections.namedtuple('PersonDetection', ['face', 'score'])
PersonDetection.__doc__ = """One person found in a frame: the face :class:`Box` (pixels) and
the detector's score (0..1)."""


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
        id: stable track id ("b1", "b2", ...; never reused within a tracker's life).
        face: the last matched face :class:`Box`.
        score: the last detection score.
        first_seen_s, last_seen_s: clock seconds of the first and the latest match.
        visible: matched in the latest frame.
    """

    def __init__(self, track_id, detection, now_s):
        self.id = track_id
        self.face = detection.face
        self.score = detection.score
        self.first_seen_s = now_s
        self.last_seen_s = now_s
        self.visible = True

    def seen_s(self, now_s):
        """Seconds since this person was first seen."""
        return max(0.0, now_s - self.first_seen_s)

    def __repr__(self):
        return 'Track(%s, face=%s, visible=%s)' % (self.id, tuple(int(v) for v in self.face), self.visible)


class PeopleTracker:
    """Gives each detected person a stable id across frames.

    Args:
        max_people: at most this many tracks at a time; extra detections (smallest
            faces, i.e. furthest away, first) are ignored.
        track_timeout_s: a track unmatched this long is dropped (> 0).
        min_iou: lowest face-box IoU that counts as the same person.
        max_jump_faces: without overlap, a detection whose centre lies within this many
            face widths of a track's centre still continues it.

    Raises:
        PeopleError: naming a bad setting.
    """

    def __init__(self, max_people=3, track_timeout_s=1.0, min_iou=0.2, max_jump_faces=1.5):
        if int(max_people) != max_people or max_people < 1:
            raise PeopleError('max_people must be a whole number >= 1, got %r' % (max_people,))
        if not track_timeout_s > 0:
            raise PeopleError('track_timeout_s must be > 0, got %r' % (track_timeout_s,))
        self.max_people = int(max_people)
        self.track_timeout_s = float(track_timeout_s)
        self.min_iou = float(min_iou)
        self.max_jump_faces = float(max_jump_faces)
        self._tracks = []
        self._next_id = 1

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
            track.face, track.last_seen_s, track.visible = face, now_s, True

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
            for di, det in enumerate(detections):
                overlap = iou(track.face, det.face)
                if overlap >= self.min_iou:
                    pairs.append((overlap, ti, di))
                else:
                    dist = np.hypot(_cx(track.face) - _cx(det.face), _cy(track.face) - _cy(det.face))
                    faces = dist / max(track.face.w, 1.0)
                    if faces <= self.max_jump_faces:
                        # Ranked below every overlapping pair, nearer first.
                        pairs.append((-faces, ti, di))
        used_tracks, used_dets = set(), set()
        for track in self._tracks:
            track.visible = False
        for _, ti, di in sorted(pairs, reverse=True):
            if ti in used_tracks or di in used_dets:
                continue
            used_tracks.add(ti)
            used_dets.add(di)
            track, det = self._tracks[ti], detections[di]
            track.face, track.score, track.last_seen_s, track.visible = det.face, det.score, now_s, True
        self._tracks = [t for t in self._tracks if t.visible or now_s - t.last_seen_s <= self.track_timeout_s]
        unmatched = [detections[di] for di in range(len(detections)) if di not in used_dets]
        for det in sorted(unmatched, key=lambda d: -d.face.w * d.face.h):
            if len(self._tracks) >= self.max_people:
                break
            self._tracks.append(Track('b%d' % self._next_id, det, now_s))
            self._next_id += 1
        return self.tracks


def _cx(box):
    return box.x + box.w / 2.0


def _cy(box):
    return box.y + box.h / 2.0
