"""One answer per frame from each rule set, for judging the rules against labelled frames.

The live nodes use the rules with their own state (a held gesture, a fall window, the
hand a demo follows); ``evaluate`` asks each rule set the per-frame question instead:
which class does this one frame show? Every entry of :data:`FRAME_RULES` says which
MediaPipe solution and parts it needs, which parts a frame must have for a person to be
there (``Layout.frame_problem``: the one "nobody" check), and returns one class name per
frame, ``''`` when a person is there but no rule matched (evaluate's "nothing").

- ``hand``, ``drone``: the hand a demo follows (``select_hand(..., 'any')``: the right
  hand when both are seen) through :class:`AngleRules` or :class:`ExtensionRules`;
  ``none`` (no rule matched) is ``''``.
- ``posture``: :meth:`PostureRules.action` (LEFT, RIGHT, GO, BACK or '').
- ``fall``: :meth:`FallDetector.frame_is_fallen` without its window: ``fallen`` or ''.
- ``arm``: :meth:`ArmPoseRules.classify` (NORMAL, ALL_HANDS_UP, ... or '').

This module never imports rospy.
"""

import collections

from sk_tracking.perception.layout import Layout
from sk_tracking.rules.arm_pose_rules import ArmPoseRules
from sk_tracking.rules.body import PostureRules
from sk_tracking.rules.fall import FallDetector
from sk_tracking.rules.hand import NO_GESTURE, AngleRules, ExtensionRules, select_hand

HAND_PARTS = ('right_hand', 'left_hand')

#: The class the fall rule set gives a fallen frame.
FALLEN = 'fallen'


class FrameRules(collections.namedtuple('FrameRules', ['solution', 'parts', 'required_parts', 'label', 'help'])):
    """A rule set asked one frame at a time.

    Attributes:
        solution: the MediaPipe solution that gives its parts ('hands' or 'pose').
        parts: the parts it reads.
        required_parts: parts a frame must have (none: any one of ``parts`` will do).
        label: callable ``(landmarks, width, height) -> str``: the frame's class, '' for
            none; called only on frames in which a person was found.
        help: one line for ``--help``.
    """

    __slots__ = ()

    def problem(self, landmarks):
        """Why the frame holds nobody for these rules ('' when a person is there).

        Args:
            landmarks: dict part -> (n, 4) array or None; parts the rules do not read
                are ignored.
        """
        layout = _layout(self.parts)
        return layout.frame_problem({p: landmarks.get(p) for p in self.parts}, self.required_parts)

    def classify(self, landmarks, width, height):
        """(found, problem): the frame's class ('' for none) and why nobody is there ('' if someone is)."""
        problem = self.problem(landmarks)
        if problem:
            return '', problem
        return self.label(landmarks, width, height), ''


_LAYOUTS = {}


def _layout(parts):
    if parts not in _LAYOUTS:
        _LAYOUTS[parts] = Layout(parts)
    return _LAYOUTS[parts]


def _hand_rules(rules, text):
    def label(landmarks, width, height):
        _, hand = select_hand(landmarks, 'any')
        gesture = rules.classify(hand, width, height).gesture
        return '' if gesture == NO_GESTURE else gesture
    return FrameRules('hands', HAND_PARTS, (), label, text)


def _pose_rules(frame_rule, text):
    return FrameRules('pose', ('pose',), ('pose',),
                      lambda landmarks, width, height: frame_rule(landmarks['pose'], width, height), text)


def _frame_rules():
    posture, arms, fall = PostureRules(), ArmPoseRules(), FallDetector()
    return collections.OrderedDict([
        ('hand', _hand_rules(AngleRules(), "the manual's finger-angle gestures (fist, one ... six, OK, ...)")),
        ('drone', _hand_rules(ExtensionRules(), "the drone report's extended-finger gestures (fist, one, ... love)")),
        ('posture', _pose_rules(posture.action, 'the posture control: LEFT, RIGHT, GO or BACK')),
        ('fall', _pose_rules(lambda pose, w, h: FALLEN if fall.frame_is_fallen(pose, w, h) else '',
                             'the fall rule of one frame: %s' % FALLEN)),
        ('arm', _pose_rules(arms.classify, "the arm manual's poses (NORMAL, ALL_HANDS_UP, ...)")),
    ])


#: Rule-set name -> :class:`FrameRules` (``evaluate --rules``).
FRAME_RULES = _frame_rules()
