"""People followed across frames: each detected person keeps a track id.

:class:`PeopleTracker` keeps ids stable with greedy IoU matching of face boxes (each
moved on by the track's velocity, a constant-velocity motion model), falling back to
centroid distance (in face widths, a gate that widens the longer a track was unseen) for
a head that moved further than its own size, and forgets a track unseen for
``track_timeout_s``. The detections come from :class:`sk_tracking.people.finder.PeopleFinder`.

Nothing here imports rospy; times are plain seconds from whatever clock the caller uses
(ROS time in the node, so a replay in video time behaves as it does live).
"""

from typing import Callable, List, Optional, Tuple

import numpy as np

from sk_tracking.people.boxes import (Box, PeopleError, PersonDetection, centre_distance, centre_x, centre_y, iou,
                                      shifted)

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

    def __init__(self, track_id: str, detection: PersonDetection, now_s: float):
        self.id = track_id
        self.face = detection.face
        self.body = detection.body
        self.score = detection.score
        self.velocity: Tuple[float, float] = (0.0, 0.0)
        self.first_seen_s = now_s
        self.last_seen_s = now_s
        self.visible = True

    def seen_s(self, now_s: float) -> float:
        """Seconds since this person was first seen."""
        return max(0.0, now_s - self.first_seen_s)

    def predicted(self, now_s: float, horizon_s: float) -> Tuple[Box, Optional[Box]]:
        """The face and body boxes moved on by the velocity to ``now_s`` (at most ``horizon_s`` ahead).

        Returns:
            (face, body): :class:`Box` values; body is None for a track never seen by the body cue.
        """
        dt = min(max(0.0, now_s - self.last_seen_s), horizon_s)
        dx, dy = self.velocity[0] * dt, self.velocity[1] * dt
        return shifted(self.face, dx, dy), (None if self.body is None else shifted(self.body, dx, dy))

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

    def __init__(self, max_people: int = 3, track_timeout_s: float = 1.0, min_iou: float = 0.2,
                 max_jump_faces: float = 1.5, max_jump_bodies: float = 0.25, gate_growth_per_s: float = 1.0,
                 velocity_smoothing: float = 0.5, max_speed_faces_per_s: float = 20.0,
                 min_new_body_score: float = 0.7, new_id: Optional[Callable[[], str]] = None):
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
        self._tracks: List[Track] = []
        self._next_id = 1
        self._new_id = new_id if new_id is not None else self._counted_id

    def _counted_id(self) -> str:
        track_id = 'b%d' % self._next_id
        self._next_id += 1
        return track_id

    @property
    def tracks(self) -> List[Track]:
        """Current tracks (visible or coasting within their timeout), oldest first."""
        return list(self._tracks)

    def get(self, track_id: str) -> Optional[Track]:
        """The track with this id, or None."""
        for track in self._tracks:
            if track.id == track_id:
                return track
        return None

    def confirm(self, track_id: str, face: Box, now_s: float) -> None:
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

    def _move(self, track: Track, face: Box, now_s: float) -> None:
        dt = now_s - track.last_seen_s
        if dt > 0:
            limit = self.max_speed_faces_per_s * max(face.w, 1.0)
            measured = [float(np.clip(d / dt, -limit, limit))
                        for d in (centre_x(face) - centre_x(track.face), centre_y(face) - centre_y(track.face))]
            a = self.velocity_smoothing
            track.velocity = (a * measured[0] + (1.0 - a) * track.velocity[0],
                              a * measured[1] + (1.0 - a) * track.velocity[1])
        a = self.velocity_smoothing
        w = a * face.w + (1.0 - a) * track.face.w
        h = a * face.h + (1.0 - a) * track.face.h
        if track.body is not None:  # a body not seen this time moves with the face
            dx, dy = centre_x(face) - centre_x(track.face), centre_y(face) - centre_y(track.face)
            track.body = shifted(track.body, dx, dy)
        track.face = Box(centre_x(face) - w / 2.0, centre_y(face) - h / 2.0, w, h)
        track.last_seen_s = now_s

    def update(self, detections: List[PersonDetection], now_s: float) -> List[Track]:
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
                near = centre_distance(face, det.face) / (self.max_jump_faces * max(track.face.w, 1.0) * widen)
                if body is not None and det.body is not None:
                    body_gate = self.max_jump_bodies * max(body.w, 1.0) * widen
                    near = min(near, centre_distance(body, det.body) / body_gate)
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
