"""Live classification of landmark frames with a trained bundle, without ROS.

Per frame: the model's top class and its probability
(:func:`sk_tracking.learning.probabilities.top_classes`); the class is accepted when the
probability reaches the class's threshold (the original project: 0.7, and 0.6 for one
class); it is reported once the same class has been accepted for ``smoothing_frames``
frames in a row (:class:`sk_tracking.learning.smoothing.Smoother`). A frame missing a part
the model needs reports an empty name, so consumers can tell "nothing recognised" from a
stale gesture; so does a frame in which nobody was found (no part of the model a
detection, or a part with every landmark in one point:
:meth:`sk_tracking.perception.layout.Layout.frame_problems`), whatever the bundle's
metadata or the ``required_parts`` parameter say. "Nobody" is never a class.
"""

import collections
from typing import Any, Dict, List, Mapping, Optional, Sequence

import numpy as np

from sk_tracking.core.tuning import Tunable, TuningError, check_names, finite_number, whole_number
from sk_tracking.learning.detector_parameters import DEFAULT_THRESHOLD, DETECTOR_PARAMETERS
from sk_tracking.learning.probabilities import top_classes
from sk_tracking.learning.smoothing import Smoother
from sk_tracking.perception.layout import Layout

#: The most smoothing frames live tuning offers (unless the node started with more):
#: about 3 s at 30 frames/s, past which a gesture reaches the robot too late to steer it.
MAX_TUNED_SMOOTHING_FRAMES = 100

#: What the detector's live tuning changes: the declaration's tunable parameters.
TUNABLE = DETECTOR_PARAMETERS.tunable_names()

FrameResult = collections.namedtuple('FrameResult', [
    'name', 'probability', 'action', 'top_name', 'top_probability', 'reason'])
FrameResult.__doc__ = """What the detector makes of one frame.

Attributes:
    name: the reported class, '' when nothing is recognised.
    probability: the probability of ``name`` (0.0 when ``name`` is '').
    action: the mapped robot action, '' for none.
    top_name, top_probability: the model's raw answer for this frame ('' and 0.0 when
        it could not run), for overlays and debugging.
    reason: why ``name`` is empty ('missing pose', 'degenerate pose', 'nobody found',
        'below threshold 0.70', 'smoothing 1/3'), '' when it is not.
"""


class Detector:
    """Classifies frames with a bundle and applies thresholds, smoothing and actions.

    Args:
        bundle: a loaded ``sk_tracking.learning.bundle.Bundle``.
        thresholds: dict class -> minimum probability, overriding ``default_threshold``.
        default_threshold: minimum probability for other classes, in [0, 1].
        smoothing_frames: consecutive frames a class must hold before it is reported.
        action_map: an ``sk_tracking.core.actions.ActionMap`` (or anything with
            ``lookup(name, probability)``), or None for no actions.
        required_parts: parts a frame must have present; the bundle's own (parts present
            in every training row) when None. A frame holding nobody gets no class
            whatever these are.

    Raises:
        ValueError: on a threshold outside [0, 1], bad smoothing frames, an unknown
            class in ``thresholds`` or a required part the model does not read.
    """

    def __init__(self, bundle: Any, thresholds: Optional[Mapping[str, float]] = None,
                 default_threshold: float = DEFAULT_THRESHOLD, smoothing_frames: int = 1,
                 action_map: Any = None, required_parts: Optional[Sequence[str]] = None):
        self.bundle = bundle
        self.thresholds = dict(thresholds or {})
        unknown = [c for c in self.thresholds if c not in bundle.classes]
        if unknown:
            raise ValueError('thresholds for unknown classes %s (the model has %s)'
                             % (', '.join(unknown), ', '.join(bundle.classes)))
        for c, t in list(self.thresholds.items()) + [('default', default_threshold)]:
            if not 0.0 <= float(t) <= 1.0:
                raise ValueError('threshold for %s must be within [0, 1], got %r' % (c, t))
        self.default_threshold = float(default_threshold)
        self.smoother = Smoother(smoothing_frames)
        self._start_frames = self.smoother.frames
        self.action_map = action_map
        parts = bundle.required_parts if required_parts is None else tuple(required_parts)
        extra = [p for p in parts if p not in bundle.layout.parts]
        if extra:
            raise ValueError('required part %s is not read by the model (%s)'
                             % (', '.join(extra), ','.join(bundle.layout.parts)))
        self.required_parts = tuple(parts)
        self._checked_layouts: set = set()

    def threshold(self, name: str) -> float:
        """The minimum probability at which ``name`` is accepted."""
        return self.thresholds.get(name, self.default_threshold)

    def tunables(self) -> List[Tunable]:
        """What :meth:`tune` changes, as :class:`sk_tracking.core.tuning.Tunable` values: the
        declaration's tunable parameters (bounds, doc) with the values in force."""
        return DETECTOR_PARAMETERS.tunables(
            {'threshold': self.default_threshold, 'smoothing_frames': self.smoother.frames},
            maximum={'smoothing_frames': max(MAX_TUNED_SMOOTHING_FRAMES, self._start_frames)})

    def tune(self, **changes: Any) -> Dict[str, Any]:
        """Changes the default threshold and the smoothing while it runs.

        ``threshold`` applies to every class without its own entry in ``thresholds``;
        ``smoothing_frames`` counts the frames the current class already held (a lower
        value can publish it at the next frame). The caller serialises this with
        :meth:`update` (the node holds its lock).

        Args:
            changes: ``threshold`` (a probability in [0, 1]) and/or ``smoothing_frames``
                (a whole number in [1, the tunables' maximum]).

        Returns:
            dict: both settings as they are in force after the call.

        Raises:
            TuningError: an unknown name, or a value out of range, NaN or infinite:
                nothing is changed.
        """
        check_names(changes, TUNABLE)
        bounds = {t.name: t for t in self.tunables()}
        threshold, frames = self.default_threshold, self.smoother.frames
        if 'threshold' in changes:
            low, high = bounds['threshold'].minimum, bounds['threshold'].maximum
            threshold = finite_number('threshold', changes['threshold'])
            if not low <= threshold <= high:
                raise TuningError('threshold must be within [%g, %g], got %g' % (low, high, threshold))
        if 'smoothing_frames' in changes:
            frames = whole_number('smoothing_frames', changes['smoothing_frames'],
                                  bounds['smoothing_frames'].minimum, bounds['smoothing_frames'].maximum)
        self.default_threshold, self.smoother.frames = threshold, frames
        return {'threshold': threshold, 'smoothing_frames': frames}

    def check_layout(self, layout: Layout) -> None:
        """Raises ``bundle.LayoutMismatchError`` when ``layout`` lacks a part the model reads."""
        if layout not in self._checked_layouts:
            self.bundle.check_layout(layout)
            self._checked_layouts.add(layout)

    def reset(self) -> None:
        """Forgets the smoothing history (e.g. after a gap in the input)."""
        self.smoother.reset()

    def update(self, layout: Layout, landmarks: Mapping[str, Optional[np.ndarray]]) -> FrameResult:
        """Classifies one frame.

        Args:
            layout: the frame's Layout (as ``HolisticReader.read`` returns it).
            landmarks: dict part -> (n, 4) array, or None for an absent part.

        Returns:
            a :class:`FrameResult`.

        Raises:
            LayoutMismatchError: when the frame's layout lacks a part the model reads.
        """
        self.check_layout(layout)
        row, present = self.bundle.layout.pack({p: landmarks.get(p) for p in self.bundle.layout.parts})
        problem = self.bundle.layout.frame_problems(row, present, self.required_parts)
        if problem:  # nobody (or not the parts the model needs): never a class
            self.smoother.reset()
            return FrameResult('', 0.0, '', '', 0.0, problem)
        names, probs = top_classes(self.bundle.model, row[None])
        top, prob = str(names[0]), float(probs[0])
        accepted = top if prob >= self.threshold(top) else ''
        name = self.smoother.update(accepted)
        if not accepted:
            reason = 'below threshold %.2f' % self.threshold(top)
        elif not name:
            reason = 'smoothing %d/%d' % (self.smoother.count, self.smoother.frames)
        else:
            reason = ''
        if not name:
            return FrameResult('', 0.0, '', top, prob, reason)
        action = self.action_map.lookup(name, prob) if self.action_map is not None else ''
        return FrameResult(name, prob, action, top, prob, '')
