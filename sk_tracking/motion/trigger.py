"""When a motion fires: the trigger rule over per-frame class probabilities."""

import collections
import math

import numpy as np

from sk_tracking.motion.window import STILL


TriggerState = collections.namedtuple('TriggerState', ['fired', 'name', 'probability', 'state'])
TriggerState.__doc__ = """What the trigger decided for one frame.

Attributes:
    fired: True on the one frame a motion fires.
    name: the fired class ('' when not firing).
    probability: its confidence (0 when not firing).
    state: 'settling', 'armed', 'refractory' (for logs and tests).
"""


class MotionTrigger:
    """When a motion fires: once per performed motion, at its most confident moment.

    The drone report's classifier read a buffer of frames and had two bad choices
    after each decision: clear the buffer (and lose the motion being performed, so the
    next decisions saw half motions and were wrong) or keep it (and decide again on
    every frame, firing the same motion many times). Here the window always slides and
    is never cleared; instead each frame's class probabilities go through this rule:

    1. **Armed only after settling.** The hand must be slow (wrist under
       ``settle_speed_palms_per_s``, averaged over ``settle_s``) for ``settle_s``
       seconds and the model must not be confident of any motion. A continuous wave or
       the start of a new stroke cannot fire until the hand has rested once.
    2. **Peak, at the end of a stroke.** While armed, frames whose best non-still class
       has probability >= ``threshold`` *and* where the hand is slowing (speed under
       ``peak_speed_palms_per_s``) are candidates: the end of a stroke, when the whole
       motion is in the window. Mid-circle, the first half looks like a curved swipe,
       but the hand is fast there, so it is not a candidate. The candidate with the
       highest probability wins; it fires once ``peak_frames`` frames pass without a
       higher one (the peak is confirmed), or the hand has settled.
    3. **Refractory period.** For ``refractory_s`` after firing nothing fires: the
       window still holds the motion and would otherwise fire it again as it slides
       out; then rule 1 applies again (settle, and the model no longer confident).

    ``still`` never fires. Slow drift stays below the threshold because the model is
    trained with drifting "still" windows and because rule 2 needs a confident motion.

    Args:
        threshold: lowest probability that can fire, in [0, 1].
        peak_frames: frames without a higher candidate that confirm a peak (>= 1).
        refractory_s: seconds after firing during which nothing fires (>= 0).
        settle_s: seconds the hand must stay slow before arming again (>= 0).
        settle_speed_palms_per_s: "slow", in palm lengths per second (> 0).
        peak_speed_palms_per_s: the hand speed under which a stroke is ending (> 0).
    """

    def __init__(self, threshold=0.8, peak_frames=3, refractory_s=1.0, settle_s=0.3,
                 settle_speed_palms_per_s=1.5, peak_speed_palms_per_s=4.0):
        self.threshold = float(threshold)
        self.peak_frames = int(peak_frames)
        self.refractory_s = float(refractory_s)
        self.settle_s = float(settle_s)
        self.settle_speed_palms_per_s = float(settle_speed_palms_per_s)
        self.peak_speed_palms_per_s = float(peak_speed_palms_per_s)
        self.reset()

    def reset(self):
        """Back to settling (hand lost, window restarted)."""
        self._armed = False
        self._slow_since_s = None
        self._refractory_until_s = -math.inf
        self._candidate = None  # (name, probability, frames since it was the best)

    def update(self, stamp_s, classes, probabilities, speed_palms_per_s):
        """One frame.

        Args:
            stamp_s: frame time, seconds.
            classes: class names, in ``probabilities`` order.
            probabilities: the model's probabilities for this window.
            speed_palms_per_s: the hand's speed (see ``MotionWindow.speed_palms_per_s``).

        Returns:
            a :class:`TriggerState`.
        """
        probabilities = np.asarray(probabilities, dtype=np.float64)
        best_name, best_p = '', 0.0
        for name, p in zip(classes, probabilities):
            if name != STILL and p > best_p:
                best_name, best_p = str(name), float(p)
        slow = speed_palms_per_s < self.settle_speed_palms_per_s
        if not slow:
            self._slow_since_s = None
        elif self._slow_since_s is None:
            self._slow_since_s = stamp_s
        settled = slow and stamp_s - self._slow_since_s >= self.settle_s

        if stamp_s < self._refractory_until_s:
            return TriggerState(False, '', 0.0, 'refractory')
        if not self._armed:
            if settled and best_p < self.threshold:
                self._armed = True
            else:
                return TriggerState(False, '', 0.0, 'settling')

        if best_p >= self.threshold and speed_palms_per_s < self.peak_speed_palms_per_s:
            if self._candidate is None or best_p > self._candidate[1]:
                self._candidate = (best_name, best_p, 0)
            else:
                self._candidate = (self._candidate[0], self._candidate[1], self._candidate[2] + 1)
        elif self._candidate is not None:
            self._candidate = (self._candidate[0], self._candidate[1], self._candidate[2] + 1)
        if self._candidate is not None and (self._candidate[2] >= self.peak_frames or settled):
            name, p, _ = self._candidate
            self._candidate = None
            self._armed = False
            self._refractory_until_s = stamp_s + self.refractory_s
            return TriggerState(True, name, p, 'refractory')
        return TriggerState(False, '', 0.0, 'armed')
