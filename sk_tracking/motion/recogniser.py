"""Window + model + trigger + action map, one call per frame."""

import collections
from typing import Any, Optional

import numpy as np

from sk_tracking.learning.probabilities import class_probabilities
from sk_tracking.motion.trigger import MotionTrigger
from sk_tracking.motion.window import MotionWindow


MotionResult = collections.namedtuple('MotionResult', ['name', 'probability', 'action', 'hand_seen', 'state'])
MotionResult.__doc__ = """One frame's outcome.

Attributes:
    name: the fired motion ('' on every other frame).
    probability: its confidence (0 otherwise).
    action: its mapped action ('' when unmapped, below the map's threshold, or no fire).
    hand_seen: False when the frame had no usable hand (the node publishes an empty Gesture).
    state: the trigger's state, or 'no hand' / 'filling'.
"""


class MotionRecogniser:
    """Frames in, fired motions out: a window, a motion model, a trigger and an action map.

    Args:
        model: a fitted motion pipeline (``MotionFeatures`` first) with ``classes_``.
        window: a :class:`MotionWindow` with the model's ``window_s`` and ``n_frames``.
        trigger: a :class:`MotionTrigger`.
        action_map: an ``sk_tracking.core.actions.ActionMap`` or None.
        speed_span_s: span of the speed estimate, seconds.
    """

    def __init__(self, model: Any, window: MotionWindow, trigger: MotionTrigger, action_map: Any = None,
                 speed_span_s: float = 0.2):
        self.model = model
        self.window = window
        self.trigger = trigger
        self.action_map = action_map
        self.speed_span_s = float(speed_span_s)
        self.classes = [str(c) for c in model.classes_]

    def update(self, stamp_s: float, hand: Optional[np.ndarray]) -> MotionResult:
        """One frame of the tracked hand.

        Args:
            stamp_s: frame time, seconds.
            hand: (21, 4) landmarks, or None when the hand is not seen.

        Returns:
            a :class:`MotionResult`.
        """
        if hand is None:
            self.window.clear()
            self.trigger.reset()
            return MotionResult('', 0.0, '', False, 'no hand')
        self.window.add(stamp_s, hand)
        row = self.window.row()
        if row is None:
            self.trigger.reset()
            return MotionResult('', 0.0, '', True, 'filling')
        probabilities = class_probabilities(self.model, row.reshape(1, -1))[0]
        speed = self.window.speed_palms_per_s(self.speed_span_s)
        decision = self.trigger.update(stamp_s, self.classes, probabilities, speed)
        action = ''
        if decision.fired and self.action_map is not None:
            action = self.action_map.lookup(decision.name, decision.probability)
        return MotionResult(decision.name, decision.probability, action, True, decision.state)
