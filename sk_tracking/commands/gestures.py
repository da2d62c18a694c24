"""``gestures PATH --rules NAME``: rule-based gestures of every image or video frame, as JSON lines.

Every rule set is one entry of :data:`RULE_SETS`: the MediaPipe solution and parts it
needs, and a function ``evaluate(detection) -> dict`` whose keys are merged into the
frame's JSON object (``{"frame": i, **evaluate(detection)}``). A new rule set (body
postures, say) is one more entry there.
"""

import collections
import json
import os
import sys

from sk_tracking.perception.landmark_detector import LandmarkDetector, PerceptionError
from sk_tracking.perception.source_registry import open_source
from sk_tracking.perception.sources import SourceError
from sk_tracking.rules.hand import AngleRules, ExtensionRules

HAND_SIDES = ('right_hand', 'left_hand')

RuleSet = collections.namedtuple('RuleSet', ['solution', 'parts', 'evaluate', 'help'])


def hand_records(rules, detection):
    """One record per detected hand: side, gesture and the five finger angles (degrees)."""
    hands = []
    for side in HAND_SIDES:
        hand = detection.landmarks.get(side)
        if hand is None:
            continue
        result = rules.classify(hand, detection.width, detection.height)
        hands.append({'side': side, 'gesture': result.gesture,
                      'angles': [round(a, 2) for a in result.angles_deg]})
    return {'hands': hands}


def _hand_rule_set(rules, text):
    return RuleSet('hands', HAND_SIDES, lambda detection: hand_records(rules, detection), text)


def _body_rule_set(key, frame_rule, text):
    """A pose rule set: ``key`` is the person's per-frame result (no debounce or window,
    so photos in a folder do not leak into each other)."""
    def evaluate(detection):
        pose = detection.landmarks.get('pose')
        return {key: frame_rule(pose, detection.width, detection.height)}
    return RuleSet('pose', ('pose',), evaluate, text)


def _body_rule_sets():
    from sk_tracking.rules.arm_pose_rules import ArmPoseRules
    from sk_tracking.rules.body import PostureRules
    from sk_tracking.rules.fall import FallDetector
    from sk_tracking.control.rccar import WristStates, rc_command
    posture, arms, fall, wrists = PostureRules(), ArmPoseRules(), FallDetector(), WristStates()
    return {
        'posture': _body_rule_set('posture', posture.action,
                                  "the manual's posture control: LEFT, RIGHT, GO, BACK or \"\""),
        'fall': _body_rule_set('fall', lambda p, w, h: p is not None and fall.frame_is_fallen(p, w, h),
                               "the manual's fall rule plus the torso tilt: true or false"),
        'arm': _body_rule_set('arm', arms.classify, "the arm manual's poses (NORMAL, ALL_HANDS_UP, ...) or \"\""),
        'rccar': _body_rule_set('rccar', lambda p, w, h: rc_command(wrists.states(p, w, h)),
                                'the Robomaster report\'s "direction,movement" or ""'),
    }


#: Rule-set name -> RuleSet. Add an entry to add a ``--rules`` choice.
RULE_SETS = {
    'hand': _hand_rule_set(AngleRules(), "the manual's finger-angle gestures in 3-D (fist, one ... six, OK, ...)"),
    'drone': _hand_rule_set(ExtensionRules(), "the drone report's tip-beyond-PIP rules in the 3-D hand frame"),
}
RULE_SETS.update(_body_rule_sets())


def register(subparsers):
    p = subparsers.add_parser('gestures', help='print the rule-based gestures of an image, folder or video',
                              description='Runs MediaPipe and a rule set on every image or video frame and '
                                          'prints one JSON object per frame, e.g. {"frame": 0, "hands": '
                                          '[{"side": "right_hand", "gesture": "fist", "angles": [...]}]}.')
    p.add_argument('path', help='an image, a folder of images, or a video file')
    p.add_argument('--rules', choices=sorted(RULE_SETS), default='hand',
                   help='; '.join('%s: %s' % (k, v.help) for k, v in sorted(RULE_SETS.items())))
    p.add_argument('--solution', choices=('holistic', 'hands', 'pose'), default=None,
                   help="MediaPipe solution (default: the rule set's; holistic finds hands only with a body)")
    p.add_argument('--json', action='store_true', help='one JSON object per frame (the only output format)')
    p.add_argument('--max-frames', type=int, default=None, help='stop after this many frames')
    p.add_argument('--mirrored', action='store_true', help='the input is a mirrored selfie view')
    p.set_defaults(func=run)


def run(args):
    from sk_tracking.commands import CommandError
    if not os.path.exists(args.path):
        raise CommandError('%s: no such file or folder' % args.path)
    rule_set = RULE_SETS[args.rules]
    solution = args.solution or rule_set.solution
    try:
        source = open_source(args.path)
    except SourceError as exc:
        raise CommandError(str(exc)) from None
    still_images = source.still_images
    try:
        with source, LandmarkDetector(solution, rule_set.parts, static_image_mode=still_images,
                                      mirrored=args.mirrored) as detector:
            for frame in source:
                if args.max_frames is not None and frame.index >= args.max_frames:
                    break
                record = {'frame': frame.index}
                record.update(rule_set.evaluate(detector.process(frame.image)))
                sys.stdout.write(json.dumps(record) + '\n')
    except (PerceptionError, SourceError) as exc:
        raise CommandError(str(exc)) from None
    return 0
