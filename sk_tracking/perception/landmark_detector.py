"""One interface over MediaPipe's holistic, hands and pose solutions.

Handedness convention (decided here, once, for the whole project): ``right_hand`` and
``left_hand`` are the person's own right and left hands, and so are pose's LEFT_* and
RIGHT_* landmarks, for an ordinary (not mirrored) camera image. MediaPipe's Holistic
and Pose already name sides that way on such an image; its Hands solution assumes a
mirrored selfie image, so its "Right" label is swapped here. For a mirrored input set
``mirrored=True`` and every side is swapped back.

The mediapipe import is deferred to the first detector so that code that only needs
the layout does not pay for it.
"""

import collections
import time
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from sk_tracking.core.errors import ConfigurationError
from sk_tracking.perception.landmarks import Pose
from sk_tracking.perception.layout import DEFAULT_PARTS, Layout
SOLUTIONS = ('holistic', 'hands', 'pose')

#: Parts each solution can fill.
SOLUTION_PARTS = {
    'holistic': ('right_hand', 'left_hand', 'pose', 'face'),
    'hands': ('right_hand', 'left_hand'),
    'pose': ('pose',),
}

#: Model complexity bundled inside the mediapipe 0.10.21 wheel (0 and 2 download).
BUNDLED_MODEL_COMPLEXITY = 1


class PerceptionError(ConfigurationError):
    """Raised on a bad solution name or a part the solution cannot provide."""


Detection = collections.namedtuple('Detection', ['landmarks', 'width', 'height', 'inference_s',
                                                 'world_landmarks'], defaults=(None,))
Detection.__doc__ = """Landmarks found in one frame.

Attributes:
    landmarks: dict part -> float64 array (n, 4) of x, y, z, visibility, or None when the
        part was not found. x and y are normalised to [0, 1] by the image width and height.
    width, height: image size in pixels.
    inference_s: seconds spent inside MediaPipe.
    world_landmarks: dict part -> float64 array (n, 4) of x, y, z in metres and the
        visibility, for the parts whose solution gives MediaPipe's world landmarks: the
        pose (holistic and pose solutions; origin midway between the hips) and the hands
        of the hands solution (origin near the hand's centre). Axes as the image's: x to
        the image's right, y down, z away from the camera. Parts without world landmarks
        (Holistic's hands, the face) are missing from the dict; None for the whole field
        when the detection was made without them (a "nobody" message, an older caller).
"""

_POSE_SWAP: Optional[np.ndarray] = None


def _pose_swap_index() -> np.ndarray:
    """Index permutation that exchanges every LEFT_* pose landmark with its RIGHT_* twin."""
    global _POSE_SWAP  # computed once; a pure function of the enum
    if _POSE_SWAP is None:
        index = list(range(len(Pose)))
        for lm in Pose:
            if lm.name.startswith('LEFT_'):
                twin = Pose['RIGHT_' + lm.name[len('LEFT_'):]]
                index[lm], index[twin] = twin, lm
            elif lm.name == 'MOUTH_LEFT':
                index[lm], index[Pose.MOUTH_RIGHT] = Pose.MOUTH_RIGHT, lm
        _POSE_SWAP = np.array(index)
    return _POSE_SWAP


def _to_array(landmark_list: Any, with_visibility: bool = True) -> Optional[np.ndarray]:
    """A MediaPipe landmark list as an (n, 4) array, None for None (a part not found)."""
    return None if landmark_list is None else _landmark_array(landmark_list, with_visibility)


def _landmark_array(landmark_list: Any, with_visibility: bool = True) -> np.ndarray:
    """A MediaPipe landmark list as an (n, 4) array of x, y, z and visibility (0 without it)."""
    lms = landmark_list.landmark
    arr = np.empty((len(lms), 4), dtype=np.float64)
    for i, lm in enumerate(lms):
        arr[i, 0] = lm.x
        arr[i, 1] = lm.y
        arr[i, 2] = lm.z
        # Hand and face landmarks carry no visibility in the legacy API (always 0.0).
        arr[i, 3] = lm.visibility if with_visibility else 0.0
    return arr


def hands_side(label: str, wrist_x: float, mirrored: bool = False) -> str:
    """The project's part name for a hand found by the Hands solution.

    Args:
        label: MediaPipe's handedness label, "Left" or "Right" (mirrored-image convention).
        wrist_x: normalised x of the wrist (unused here; kept for the tie-break caller).
        mirrored: True when the input image is a mirrored selfie view.

    Returns:
        'right_hand' or 'left_hand': the person's own hand.
    """
    del wrist_x
    is_right_label = label.lower().startswith('r')
    if mirrored:
        return 'right_hand' if is_right_label else 'left_hand'
    return 'left_hand' if is_right_label else 'right_hand'


def assign_hand_sides(hands: Sequence[Tuple[str, float, np.ndarray]], mirrored: bool = False) -> Dict[str, np.ndarray]:
    """Gives each detected hand a side, resolving the case where both get the same label.

    MediaPipe's handedness classifier sometimes labels both hands of one image alike.
    Then the hands are told apart by position: facing an unmirrored camera, the person's
    right hand is the one further left in the image.

    Args:
        hands: list of (label, score, array(21, 4)).
        mirrored: True when the input image is a mirrored selfie view.

    Returns:
        dict side -> array for at most two hands (best score first).
    """
    hands = sorted(hands, key=lambda h: -h[1])[:2]
    sides = [hands_side(label, arr[0, 0], mirrored) for label, _, arr in hands]
    if len(hands) == 2 and sides[0] == sides[1]:
        xs = [arr[0, 0] for _, _, arr in hands]
        leftmost = int(np.argmin(xs))
        image_left_side = 'left_hand' if mirrored else 'right_hand'
        image_right_side = 'right_hand' if mirrored else 'left_hand'
        sides = [image_left_side if i == leftmost else image_right_side for i in range(2)]
    return {side: arr for side, (_, _, arr) in zip(sides, hands)}


def detector_layout(solution: str, parts: Union[str, Sequence[str]] = DEFAULT_PARTS,
                    min_detection_confidence: float = 0.5, min_tracking_confidence: float = 0.5) -> Layout:
    """Checks a detector's settings without building a graph; returns its Layout.

    Raises:
        PerceptionError: on an unknown solution, a part it cannot provide or a threshold outside [0, 1].
    """
    if solution not in SOLUTIONS:
        raise PerceptionError('unknown solution %r: choose from %s' % (solution, ', '.join(SOLUTIONS)))
    layout = Layout(parts)
    missing = [p for p in layout.parts if p not in SOLUTION_PARTS[solution]]
    if missing:
        raise PerceptionError('solution %s cannot provide %s (it gives %s)'
                              % (solution, ', '.join(missing), ', '.join(SOLUTION_PARTS[solution])))
    for name, value in (('min_detection_confidence', min_detection_confidence),
                        ('min_tracking_confidence', min_tracking_confidence)):
        if not 0.0 <= float(value) <= 1.0:
            raise PerceptionError('%s must be within [0, 1], got %r' % (name, value))
    return layout


class LandmarkDetector:
    """Finds landmarks in BGR frames with one of MediaPipe's legacy solutions.

    Args:
        solution: 'holistic', 'hands' or 'pose'.
        parts: parts to report, a subset of what the solution provides.
        static_image_mode: treat every frame as unrelated (photos); False tracks across
            video frames, which is faster.
        min_detection_confidence, min_tracking_confidence: MediaPipe's thresholds, 0..1.
        max_num_hands: for the hands solution.
        mirrored: the input is a mirrored selfie image (see the module docstring).

    Raises:
        PerceptionError: on an unknown solution or a part it cannot provide.
    """

    def __init__(self, solution: str = 'holistic', parts: Union[str, Sequence[str]] = DEFAULT_PARTS,
                 static_image_mode: bool = False, min_detection_confidence: float = 0.5,
                 min_tracking_confidence: float = 0.5, max_num_hands: int = 2, mirrored: bool = False) -> None:
        self.layout = detector_layout(solution, parts, min_detection_confidence, min_tracking_confidence)
        self.solution = solution
        self.mirrored = bool(mirrored)
        import mediapipe as mp  # deferred: about a second to import
        common = dict(static_image_mode=bool(static_image_mode),
                      min_detection_confidence=float(min_detection_confidence),
                      min_tracking_confidence=float(min_tracking_confidence))
        if solution == 'holistic':
            self._model = mp.solutions.holistic.Holistic(
                model_complexity=BUNDLED_MODEL_COMPLEXITY, smooth_landmarks=True,
                refine_face_landmarks=False, **common)
        elif solution == 'hands':
            self._model = mp.solutions.hands.Hands(
                model_complexity=BUNDLED_MODEL_COMPLEXITY, max_num_hands=int(max_num_hands), **common)
        else:
            self._model = mp.solutions.pose.Pose(
                model_complexity=BUNDLED_MODEL_COMPLEXITY, smooth_landmarks=True, **common)

    def close(self) -> None:
        """Releases MediaPipe's graph."""
        if self._model is not None:
            self._model.close()
            self._model = None

    def __enter__(self) -> 'LandmarkDetector':
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def process(self, image_bgr: np.ndarray) -> Detection:
        """Finds landmarks in one BGR frame (as OpenCV reads it).

        Raises:
            PerceptionError: if the image is not an (h, w, 3) uint8 array.
        """
        if image_bgr is None or getattr(image_bgr, 'ndim', 0) != 3 or image_bgr.shape[2] != 3:
            raise PerceptionError('expected an (h, w, 3) BGR image, got %r'
                                  % (getattr(image_bgr, 'shape', type(image_bgr)),))
        height, width = image_bgr.shape[:2]
        import cv2
        rgb = cv2.cvtColor(image_bgr, cv2.COLOR_BGR2RGB)
        rgb.flags.writeable = False
        t0 = time.perf_counter()
        results = self._model.process(rgb)
        inference_s = time.perf_counter() - t0
        found, world = self._extract(results)
        landmarks = {part: found.get(part) for part in self.layout.parts}
        world = {part: world[part] for part in self.layout.parts if world.get(part) is not None}
        return Detection(landmarks, width, height, inference_s, world)

    def _extract(self, results: Any) -> Tuple[Dict[str, Optional[np.ndarray]], Dict[str, Optional[np.ndarray]]]:
        """(image landmarks, world landmarks): dicts part -> array or None."""
        found: Dict[str, Optional[np.ndarray]] = {}
        world: Dict[str, Optional[np.ndarray]] = {}
        if self.solution == 'hands':
            hands = []
            world_lists = results.multi_hand_world_landmarks or [None] * len(results.multi_hand_landmarks or [])
            for lms, handedness, world_lms in zip(results.multi_hand_landmarks or [],
                                                  results.multi_handedness or [], world_lists):
                cls = handedness.classification[0]
                # The world array rides along in the image array's row so that both get the same side.
                both = np.hstack([_landmark_array(lms, with_visibility=False),
                                  _landmark_array(world_lms, with_visibility=False)
                                  if world_lms is not None else np.full((len(lms.landmark), 4), np.nan)])
                hands.append((cls.label, cls.score, both))
            for side, both in assign_hand_sides(hands, self.mirrored).items():
                found[side] = np.ascontiguousarray(both[:, :4])
                if not np.isnan(both[0, 4]):
                    world[side] = np.ascontiguousarray(both[:, 4:])
            return found, world
        pose = _to_array(results.pose_landmarks)
        pose_world = _to_array(getattr(results, 'pose_world_landmarks', None))
        if self.solution == 'holistic':
            right = _to_array(results.right_hand_landmarks, with_visibility=False)
            left = _to_array(results.left_hand_landmarks, with_visibility=False)
            if self.mirrored:
                right, left = left, right
            found['right_hand'] = right
            found['left_hand'] = left
            face = getattr(results, 'face_landmarks', None)
            found['face'] = _to_array(face, with_visibility=False) if face is not None else None
        if self.mirrored:
            if pose is not None:
                pose = pose[_pose_swap_index()]
            if pose_world is not None:
                # Sides swapped as in the image landmarks; axes stay the mirrored image's.
                pose_world = pose_world[_pose_swap_index()]
        found['pose'] = pose
        world['pose'] = pose_world if pose is not None else None
        return found, world
