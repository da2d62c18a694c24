"""What gesture one hand shows, for the drone: by the drone rule set or by a trained bundle.

Both interpreters answer ``interpret(hand, width, height, side) -> (gesture, probability)``;
:class:`sk_tracking.control.drone_commander.DroneCommander` turns the answers into commands.
"""

import os
from typing import Any, Optional, Tuple

import numpy as np

from sk_tracking.control.drone_commands import DroneConfigError
from sk_tracking.learning import bundle as bundles
from sk_tracking.rules.hand import ExtensionRules

#: The names of the interpreters, as the ``interpreter`` parameter takes them.
INTERPRETERS = ('rules', 'learned')


class RulesInterpreter:
    """Gesture of one hand by the drone rule set (:class:`sk_tracking.rules.hand.ExtensionRules`).

    Args:
        rules: an ExtensionRules (default margins when None).
    """

    name = 'rules'

    def __init__(self, rules: Optional[ExtensionRules] = None):
        self.rules = rules or ExtensionRules()

    def interpret(self, hand: Any, width: float, height: float, side: str = 'right_hand') -> Tuple[str, float]:
        """(gesture, probability) of a (21, 4) normalised hand in a width x height image."""
        del side  # the hand frame makes the rules side-independent
        result = self.rules.classify(hand, width, height)
        return result.gesture, result.confidence


#: The trainer algorithm (``sk_tracking.learning.algorithms.ALGORITHMS``) of the learned interpreter:
#: scikit-learn's MLPClassifier, standing in for the drone report's 1-D CNN.
MLP_ALGORITHM = 'mlp'


def as_right_hand(hand: Any, side: str) -> np.ndarray:
    """A left hand mirrored (x -> 1 - x) so that a one-hand model sees every hand as a right one."""
    arr = np.array(hand, dtype=np.float64, copy=True)
    if side == 'left_hand':
        arr[:, 0] = 1.0 - arr[:, 0]
    return arr


class LearnedInterpreter:
    """Gesture of one hand by a trained one-hand bundle (``sk_tracking.learning.bundle``).

    The bundle's layout must be one hand part (right_hand); left hands are mirrored.

    Args:
        bundle: a loaded :class:`sk_tracking.learning.bundle.Bundle`.

    Raises:
        DroneConfigError: if the bundle's layout is not a single hand.
    """

    name = 'learned'

    def __init__(self, bundle: bundles.Bundle):
        if tuple(bundle.layout.parts) != ('right_hand',):
            raise DroneConfigError('model %s reads %s; the drone needs a one-hand (right_hand) model'
                                   % (bundle.name or '(unsaved)', bundle.layout.describe()))
        self.bundle = bundle

    @classmethod
    def load(cls, model: str, data_dir: str) -> 'LearnedInterpreter':
        """Loads bundle ``model`` from ``data_dir`` (~ expanded).

        Raises:
            DroneConfigError: naming the ``model`` parameter when it is empty or unloadable.
        """
        if not model:
            raise DroneConfigError('parameter model must name a trained bundle when interpreter is learned')
        try:
            return cls(bundles.load(model, os.path.expanduser(data_dir)))
        except bundles.BundleError as exc:
            raise DroneConfigError('parameter model: %s' % exc) from None

    def interpret(self, hand: Any, width: float, height: float, side: str = 'right_hand') -> Tuple[str, float]:
        """(gesture, probability) of a (21, 4) normalised hand (image size unused)."""
        del width, height
        row = as_right_hand(hand, side).reshape(1, -1)
        proba = self.bundle.model.predict_proba(row)[0]
        best = int(proba.argmax())
        return str(self.bundle.model.classes_[best]), float(proba[best])
