"""Who controls the robot: claiming and releasing control among tracked people.

MediaPipe's Pose and Holistic follow one person and jump to anyone else when that person
is occluded or leaves. Here control belongs to one explicit *operator*, a track id of
:class:`sk_tracking.people.finder.PeopleTracker`:

- nobody holds control at first; a person claims it by holding the claim gesture for
  ``claim_duration_s`` (every observation of them in that time shows it, none further
  apart than ``max_gap_s``);
- while an operator holds control nobody else can claim it, whatever they do;
- the operator releases it with the release gesture held for ``release_duration_s``,
  or loses it after being out of view for ``lost_timeout_s``.

Gestures are rules on a person's own pose landmarks (:data:`GESTURES`), chosen by name
in the action map the detector reads (an ``operator:`` block beside its ``mapping:``,
see :func:`gestures_from_action_map`) or through the ``claim_gesture`` and
``release_gesture`` parameters, which win over the file. Times are seconds of
the caller's clock (ROS time in the node). Nothing here imports rospy.
"""

import collections
import math

import numpy as np

from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.params import ParameterError, Params
from sk_tracking.perception.landmarks import Pose

#: Lowest pose visibility at which a wrist or the nose counts as seen.
MIN_VISIBILITY = 0.5


def _seen(pose, *landmarks):
    return all(pose[lm, 3] >= MIN_VISIBILITY for lm in landmarks)


def _above_head(pose, wrist):
    # Image y grows downwards: above the head means a smaller y than the nose.
    return _seen(pose, wrist, Pose.NOSE) and pose[wrist, 1] < pose[Pose.NOSE, 1]


def both_hands_up(pose):
    """Both wrists above the nose."""
    return _above_head(pose, Pose.LEFT_WRIST) and _above_head(pose, Pose.RIGHT_WRIST)


def one_hand_up(pose):
    """Exactly one wrist above the nose (a raised hand or a wave)."""
    return _above_head(pose, Pose.LEFT_WRIST) != _above_head(pose, Pose.RIGHT_WRIST)


def left_hand_up(pose):
    """The person's own left wrist above the nose, the right one not."""
    return _above_head(pose, Pose.LEFT_WRIST) and not _above_head(pose, Pose.RIGHT_WRIST)


def right_hand_up(pose):
    """The person's own right wrist above the nose, the left one not."""
    return _above_head(pose, Pose.RIGHT_WRIST) and not _above_head(pose, Pose.LEFT_WRIST)


#: Gesture name -> rule on a (33, 4) pose array of normalised x, y, z, visibility.
#: "none" never holds: as a release gesture it leaves only ``lost_timeout_s``.
GESTURES = {
    'both_hands_up': both_hands_up,
    'one_hand_up': one_hand_up,
    'left_hand_up': left_hand_up,
    'right_hand_up': right_hand_up,
    'none': lambda pose: False,
}

Event = collections.namedtuple('Event', ['kind', 'track_id', 'reason', 'stamp_s'])
Event.__doc__ = """A change of control.

Attributes:
    kind: 'claimed' or 'released'.
    track_id: the person who claimed or released.
    reason: 'gesture' (claimed or released by gesture) or 'lost' (out of view).
    stamp_s: clock seconds.
"""


class OperatorError(ConfigurationError):
    """A bad arbiter setting; the message names it."""


def gesture_rule(name, parameter='gesture'):
    """The rule of :data:`GESTURES` called ``name``.

    Raises:
        OperatorError: naming ``parameter`` and the known gestures.
    """
    try:
        return GESTURES[name]
    except (KeyError, TypeError):
        raise OperatorError('parameter %s must be one of %s, got %r'
                            % (parameter, ', '.join(sorted(GESTURES)), name)) from None


class _Hold:
    """How long one person has shown one gesture without a break."""

    def __init__(self):
        self.since_s = None
        self.last_s = None

    def update(self, shown, now_s, max_gap_s):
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
        claim_gesture, release_gesture: names from :data:`GESTURES`; they must differ.
        claim_duration_s: the claim gesture must hold this long (> 0).
        release_duration_s: the release gesture must hold this long (> 0).
        lost_timeout_s: the operator out of view this long loses control (> 0).
        max_gap_s: observations of a held gesture further apart than this restart it.

    Raises:
        OperatorError: naming a bad setting.
    """

    def __init__(self, claim_gesture='both_hands_up', release_gesture='one_hand_up',
                 claim_duration_s=1.0, release_duration_s=1.0, lost_timeout_s=2.0, max_gap_s=1.0):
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
        self.operator_id = None
        self._operator_seen_s = None
        self._claims = {}
        self._release = _Hold()

    def claim_progress(self, track_id, now_s):
        """Fraction 0..1 of the claim gesture's hold a person has reached (for display)."""
        hold = self._claims.get(track_id)
        if hold is None or hold.since_s is None or self.operator_id is not None:
            return 0.0
        return min(1.0, (now_s - hold.since_s) / self.claim_duration_s)

    def observe(self, track_id, pose, now_s):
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

    def update(self, visible_ids, now_s, tracked_ids=None):
        """Notes who is in view this frame; returns a 'lost' :class:`Event` or None.

        Args:
            visible_ids: ids of the people seen in this frame.
            now_s: clock seconds.
            tracked_ids: ids the tracker still holds (seen or coasting); a claim in
                progress survives a frame or two without a face only for these.
                Defaults to ``visible_ids``.
        """
        visible_ids = set(visible_ids)
        tracked_ids = visible_ids if tracked_ids is None else set(tracked_ids) | visible_ids
        for track_id in list(self._claims):
            if track_id not in tracked_ids:
                del self._claims[track_id]  # out of view: a claim restarts from zero
        if self.operator_id is None:
            return None
        if self.operator_id in visible_ids:
            self._operator_seen_s = now_s
            return None
        if now_s - self._operator_seen_s >= self.lost_timeout_s:
            return self._drop('lost', now_s)
        return None

    def _claim(self, track_id, now_s):
        self.operator_id = track_id
        self._operator_seen_s = now_s
        self._claims.clear()
        self._release = _Hold()
        return Event('claimed', track_id, 'gesture', now_s)

    def _drop(self, reason, now_s):
        track_id = self.operator_id
        self.operator_id = None
        self._operator_seen_s = None
        self._claims.clear()
        self._release = _Hold()
        return Event('released', track_id, reason, now_s)


#: Gestures used when neither a parameter nor the action map names one.
DEFAULT_CLAIM_GESTURE = 'both_hands_up'
DEFAULT_RELEASE_GESTURE = 'one_hand_up'
_MAP_KEYS = {'claim': 'claim_gesture', 'release': 'release_gesture'}


def gestures_from_action_map(path):
    """The claim and release gestures an action map names in its ``operator:`` block.

    The block sits beside the detector's ``mapping:`` (which ignores it)::

        mapping:
          GO: {action: GO, min_probability: 0.7}
        operator:
          claim: both_hands_up
          release: one_hand_up

    Args:
        path: the action map YAML file.

    Returns:
        dict with 'claim_gesture' and/or 'release_gesture' (empty without a block).

    Raises:
        OperatorError: the file cannot be read, or the block is not a dict of known keys
            naming known gestures; the message names the file and the key.
    """
    from sk_tracking.core.config_files import load_yaml
    data = load_yaml(path, OperatorError, 'the action mapping')
    block = data.get('operator') if isinstance(data, dict) else None
    if block is None:
        return {}
    if not isinstance(block, dict):
        raise OperatorError('%s: "operator" must be a dict with claim and release gestures, got %r' % (path, block))
    unknown = sorted(str(k) for k in block if k not in _MAP_KEYS)
    if unknown:
        raise OperatorError('%s: operator: unknown key %s (use claim, release)' % (path, ', '.join(unknown)))
    found = {}
    for key, value in block.items():
        if value not in GESTURES:
            raise OperatorError('%s: operator.%s must be one of %s, got %r'
                                % (path, key, ', '.join(sorted(GESTURES)), value))
        found[_MAP_KEYS[key]] = value
    return found


OperatorConfig = collections.namedtuple('OperatorConfig', [
    'claim_gesture', 'release_gesture', 'claim_duration_s', 'release_duration_s', 'lost_timeout_s',
    'max_people', 'min_face_confidence', 'people_topic', 'operator_topic', 'body_cue', 'min_body_confidence'],
    defaults=(True, 0.5))


def operator_config(lookup):
    """Reads the operator parameters (the publisher's own come from ``publisher_config``).

    ``claim_gesture`` / ``release_gesture``: set and non-empty, they win; otherwise the
    ``operator:`` block of the action map named by ``actions`` (the detector's file)
    decides; otherwise both_hands_up / one_hand_up.

    Raises:
        ParameterError: naming the first bad parameter.
    """
    params = Params(lookup)
    actions = params.text('actions', '')
    from_map = {}
    if actions:
        import os
        try:
            from_map = gestures_from_action_map(os.path.expanduser(actions))
        except OperatorError as exc:
            raise ParameterError('parameter actions: %s' % exc) from None
    gesture = {}
    for name, default in (('claim_gesture', DEFAULT_CLAIM_GESTURE), ('release_gesture', DEFAULT_RELEASE_GESTURE)):
        # An empty parameter (the launch file's default) leaves the choice to the action map.
        gesture[name] = params.text(name, '') or from_map.get(name, default)
        if gesture[name] not in GESTURES:
            raise ParameterError('parameter %s must be one of %s, got %r'
                                 % (name, ', '.join(sorted(GESTURES)), gesture[name]))
    config = OperatorConfig(
        claim_gesture=gesture['claim_gesture'],
        release_gesture=gesture['release_gesture'],
        claim_duration_s=params.positive('claim_duration_s', 1.0, maximum=60.0),
        release_duration_s=params.positive('release_duration_s', 1.0, maximum=60.0),
        lost_timeout_s=params.positive('lost_timeout_s', 2.0, maximum=600.0),
        max_people=params.integer('max_people', 3, minimum=1),
        min_face_confidence=params.number('min_face_confidence', 0.5, 0.0, 1.0),
        people_topic=params.text('people_topic', 'tracked_people'),
        operator_topic=params.text('operator_topic', 'operator'),
        body_cue=params.flag('body_cue', True),
        min_body_confidence=params.number('min_body_confidence', 0.5, 0.0, 1.0),
    )
    try:
        config_arbiter(config)
    except OperatorError as exc:
        raise ParameterError(str(exc)) from None
    for name in ('people_topic', 'operator_topic'):
        if not getattr(config, name):
            raise ParameterError('parameter %s must not be empty' % name)
    return config


def config_arbiter(config):
    """An :class:`OperatorArbiter` built from an :class:`OperatorConfig`."""
    return OperatorArbiter(config.claim_gesture, config.release_gesture, config.claim_duration_s,
                           config.release_duration_s, config.lost_timeout_s)
