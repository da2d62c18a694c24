"""Who controls the robot: claiming and releasing control among tracked people.

MediaPipe's Pose and Holistic follow one person and jump to anyone else when that person
is occluded or leaves. Here control belongs to one explicit *operator*, a track id of
:class:`sk_tracking.people.tracker.PeopleTracker`:

- nobody holds control at first; a person claims it by holding the claim gesture for
  ``claim_duration_s`` (every observation of them in that time shows it, none further
  apart than ``max_gap_s``);
- while an operator holds control nobody else can claim it, whatever they do;
- the operator releases it with the release gesture held for ``release_duration_s``,
  or loses it after being out of view for ``lost_timeout_s``.

The gestures are rules of :mod:`sk_tracking.people.gestures`, chosen by name. Times are
seconds of the caller's clock (ROS time in the node). Nothing here imports rospy.
"""

import collections
import math
from typing import Dict, Iterable, Optional

import numpy as np

from sk_tracking.people.gestures import (DEFAULT_CLAIM_GESTURE, DEFAULT_RELEASE_GESTURE, OperatorError,
                                         gesture_rule)

Event = collections.namedtuple('Event', ['kind', 'track_id', 'reason', 'stamp_s'])
Event.__doc__ = """A change of control.

Attributes:
    kind: 'claimed' or 'released'.
    track_id: the person who claimed or released.
    reason: 'gesture' (claimed or released by gesture) or 'lost' (out of view).
    stamp_s: clock seconds.
"""


class _Hold:
    """How long one person has shown one gesture without a break."""

    def __init__(self) -> None:
        self.since_s: Optional[float] = None
        self.last_s: Optional[float] = None

    def update(self, shown: bool, now_s: float, max_gap_s: float) -> float:
        if not shown or (self.last_s is not None and now_s - self.last_s > max_gap_s):
            self.since_s = None
        if shown:
            if self.since_s is None:
                self.since_s = now_s
            self.last_s = now_s
        else:
            self.last_s = None
        return 0.0 if self.since_s is None else now_s - self.since_s


class OperatorArbiter:
    """The claim/release state machine.

    Call :meth:`observe` with each person's pose when one was computed (any subset of
    people per frame), and :meth:`update` once per frame with the ids in view.

    Args:
        claim_gesture, release_gesture: names from
            :data:`sk_tracking.people.gestures.GESTURES`; they must differ.
        claim_duration_s: the claim gesture must hold this long (> 0).
        release_duration_s: the release gesture must hold this long (> 0).
        lost_timeout_s: the operator out of view this long loses control (> 0).
        max_gap_s: observations of a held gesture further apart than this restart it.

    Raises:
        OperatorError: naming a bad setting.
    """

    def __init__(self, claim_gesture: str = DEFAULT_CLAIM_GESTURE, release_gesture: str = DEFAULT_RELEASE_GESTURE,
                 claim_duration_s: float = 1.0, release_duration_s: float = 1.0, lost_timeout_s: float = 2.0,
                 max_gap_s: float = 1.0):
        self.claim_rule = gesture_rule(claim_gesture, 'claim_gesture')
        self.release_rule = gesture_rule(release_gesture, 'release_gesture')
        if claim_gesture == release_gesture or claim_gesture == 'none':
            raise OperatorError('parameter release_gesture must differ from claim_gesture, and '
                                'claim_gesture cannot be "none"; got %r and %r'
                                % (claim_gesture, release_gesture))
        for name, value in (('claim_duration_s', claim_duration_s), ('release_duration_s', release_duration_s),
                            ('lost_timeout_s', lost_timeout_s), ('max_gap_s', max_gap_s)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise OperatorError('parameter %s must be a finite number > 0, got %r' % (name, value))
        self.claim_gesture, self.release_gesture = claim_gesture, release_gesture
        self.claim_duration_s = float(claim_duration_s)
        self.release_duration_s = float(release_duration_s)
        self.lost_timeout_s = float(lost_timeout_s)
        self.max_gap_s = float(max_gap_s)
        self.operator_id: Optional[str] = None
        self._operator_seen_s: Optional[float] = None
        self._claims: Dict[str, _Hold] = {}
        self._release = _Hold()

    def claim_progress(self, track_id: str, now_s: float) -> float:
        """Fraction 0..1 of the claim gesture's hold a person has reached (for display)."""
        hold = self._claims.get(track_id)
        if hold is None or hold.since_s is None or self.operator_id is not None:
            return 0.0
        return min(1.0, (now_s - hold.since_s) / self.claim_duration_s)

    def observe(self, track_id: str, pose: Optional[np.ndarray], now_s: float) -> Optional[Event]:
        """Takes one person's pose landmarks and returns an :class:`Event` or None.

        Args:
            track_id: the person's track id.
            pose: (33, 4) normalised pose landmarks, or None when none were found.
            now_s: clock seconds.
        """
        if self.operator_id is None:
            shown = pose is not None and bool(self.claim_rule(np.asarray(pose)))
            held_s = self._claims.setdefault(track_id, _Hold()).update(shown, now_s, self.max_gap_s)
            if held_s >= self.claim_duration_s:
                return self._claim(track_id, now_s)
            return None
        if track_id != self.operator_id:
            # A bystander: whatever they do is not looked at while someone holds control.
            return None
        shown = pose is not None and bool(self.release_rule(np.asarray(pose)))
        if self._release.update(shown, now_s, self.max_gap_s) >= self.release_duration_s:
            return self._drop('gesture', now_s)
        return None

    def update(self, visible_ids: Iterable[str], now_s: float,
               tracked_ids: Optional[Iterable[str]] = None) -> Optional[Event]:
        """Notes who is in view this frame; returns a 'lost' :class:`Event` or None.

        Args:
            visible_ids: ids of the people seen in this frame.
            now_s: clock seconds.
            tracked_ids: ids the tracker still holds (seen or coasting); a claim in
                progress survives a frame or two without a face only for these.
                Defaults to ``visible_ids``.
        """
        visible = set(visible_ids)
        tracked = visible if tracked_ids is None else set(tracked_ids) | visible
        for track_id in list(self._claims):
            if track_id not in tracked:
                del self._claims[track_id]  # out of view: a claim restarts from zero
        if self.operator_id is None:
            return None
        if self.operator_id in visible:
            self._operator_seen_s = now_s
            return None
        if self._operator_seen_s is not None and now_s - self._operator_seen_s >= self.lost_timeout_s:
            return self._drop('lost', now_s)
        return None

    def _claim(self, track_id: str, now_s: float) -> Event:
        self.operator_id = track_id
        self._operator_seen_s = now_s
        self._claims.clear()
        self._release = _Hold()
        return Event('claimed', track_id, 'gesture', now_s)

    def _drop(self, reason: str, now_s: float) -> Event:
        track_id = self.operator_id
        self.operator_id = None
        self._operator_seen_s = None
        self._claims.clear()
        self._release = _Hold()
        return Event('released', track_id, reason, now_s)
