"""People found by their bodies: MediaPipe's pose detector, run on every person at once.

The face detector (:class:`sk_tracking.people.finder.FacePeopleDetector`) misses people
in profile, from behind, blurred or small: on the registry Sports2D video it found the
walking woman's face in 8 of the 164 frames she is in. The mediapipe wheel also carries
the detector its Pose solution starts from,
``mediapipe/modules/pose_detection/pose_detection.tflite`` (nothing is downloaded), an
SSD-style network that scores every anchor of a 224x224 input; taking every anchor above
the threshold, not only the best, finds several people. It runs here through the
``tflite-runtime`` interpreter (requirements.txt; OpenCV 4.11's TFLite importer refuses
the model's DENSIFY operator). On that video it found the woman in 157 of her 164
frames, in profile and half hidden by a tree.

What the network gives per anchor (decoded here, :func:`decode`): a score logit and 12
numbers, offsets in input pixels from the anchor's centre: a box (x, y, w, h, which is
not used: its size hardly varies) and four keypoints,

0. the middle of the hips,
1. a point on the circle that encloses the whole body, centred on the hips,
2. the middle of the shoulders,
3. a point on the circle that encloses the upper body, centred on the shoulders.

The body box is the square around that first circle. Where no face was found, the head
is put on the upper body's axis (:func:`sk_tracking.people.boxes.head_box`), calibrated on the registry video's
frames where both detectors found the same person.

Nothing here imports rospy.
"""

import collections
import math
import os
from typing import List, Sequence, Tuple

import numpy as np

from sk_tracking.people.boxes import Box, PeopleError, iou, square_tiles

#: The network's input side in pixels.
INPUT_SIZE = 224
#: SSD anchor layout of the model: one layer per stride; two anchors per cell and layer
#: (aspect ratio 1 and the scale between two layers), anchors of layers with the same
#: stride interleaved per cell. 28*28*2 + 14*14*2 + 7*7*6 = 2254 anchors.
ANCHOR_STRIDES = (8, 16, 32, 32, 32)
ANCHORS_PER_LAYER_CELL = 2
#: Offsets are in input pixels; scores are logits, clipped before the sigmoid.
SCORE_CLIP = 100.0
#: Detections whose body boxes overlap more than this are one person (the best is kept).
NMS_IOU = 0.3
#: A body whose hips -> head axis points further down than this (the sine of its angle
#: below the horizontal) is dropped: people in front of a robot stand, sit or lean, and
#: the upside-down "people" the network returns are mostly half-seen ones (registry
#: video: the walking woman entering behind a tree, her head put at her feet).
MAX_AXIS_DOWN = 0.5

BodyDetection = collections.namedtuple('BodyDetection', ['body', 'score', 'keypoints'])
BodyDetection.__doc__ = """One person found by their body.

Attributes:
    body: square :class:`sk_tracking.people.boxes.Box` (pixels) around the whole body.
    score: the detector's score, 0..1.
    keypoints: (4, 2) array of pixels: hips, full-body circle point, shoulders,
        upper-body circle point.
"""


def ssd_anchors(input_size: int = INPUT_SIZE, strides: Sequence[int] = ANCHOR_STRIDES,
                per_layer_cell: int = ANCHORS_PER_LAYER_CELL) -> np.ndarray:
    """Anchor centres (n, 2) in [0, 1] input coordinates, in the network's output order.

    Consecutive layers with the same stride share one grid: each of its cells holds the
    anchors of all those layers in a row. Anchors have a fixed unit size, so a centre is
    all an anchor contributes to the decoding.
    """
    centres = []
    layer = 0
    while layer < len(strides):
        stride = strides[layer]
        same = 1
        while layer + same < len(strides) and strides[layer + same] == stride:
            same += 1
        cells = int(math.ceil(input_size / float(stride)))
        ys, xs = np.mgrid[0:cells, 0:cells]
        grid = np.stack([(xs.ravel() + 0.5) / cells, (ys.ravel() + 0.5) / cells], axis=1)
        centres.append(np.repeat(grid, same * per_layer_cell, axis=0))
        layer += same
    return np.concatenate(centres, axis=0)


def decode(raw: np.ndarray, logits: np.ndarray, anchors: np.ndarray, min_score: float,
           input_size: int = INPUT_SIZE) -> List[Tuple[float, np.ndarray]]:
    """Anchors above ``min_score`` as (score, keypoints (4, 2) in [0, 1] input coordinates).

    Args:
        raw: (n, 12) regressor output. logits: (n,) score logits.
        anchors: (n, 2) anchor centres from :func:`ssd_anchors`.
        min_score: lowest score kept, 0..1.
    """
    scores = 1.0 / (1.0 + np.exp(-np.clip(np.asarray(logits, np.float64), -SCORE_CLIP, SCORE_CLIP)))
    out = []
    for k in np.flatnonzero(scores >= min_score):
        keypoints = raw[k, 4:12].reshape(4, 2) / float(input_size) + anchors[k]
        out.append((float(scores[k]), keypoints))
    return out


def body_box(keypoints: np.ndarray) -> Box:
    """The square :class:`Box` around the full-body circle (hips, circle point)."""
    hips = keypoints[0]
    radius = float(np.hypot(*(keypoints[1] - hips)))
    return Box(float(hips[0] - radius), float(hips[1] - radius), 2.0 * radius, 2.0 * radius)


def upright(keypoints: np.ndarray) -> bool:
    """False for a body whose hips -> circle-point axis points down by more than MAX_AXIS_DOWN."""
    axis = keypoints[1] - keypoints[0]
    length = float(np.hypot(*axis))
    return length > 0 and axis[1] / length <= MAX_AXIS_DOWN


def suppress(detections: List[BodyDetection], max_iou: float = NMS_IOU) -> List[BodyDetection]:
    """The best of every group of :class:`BodyDetection` whose body boxes overlap, best first."""
    kept: List[BodyDetection] = []
    for det in sorted(detections, key=lambda d: -d.score):
        if all(iou(det.body, k.body) <= max_iou for k in kept):
            kept.append(det)
    return kept


def model_path() -> str:
    """The pose detector inside the installed mediapipe wheel.

    Raises:
        PeopleError: the wheel has no such file.
    """
    import mediapipe
    path = os.path.join(os.path.dirname(mediapipe.__file__), 'modules', 'pose_detection', 'pose_detection.tflite')
    if not os.path.isfile(path):
        raise PeopleError('the mediapipe wheel has no pose detector at %s' % path)
    return path


class PoseBodyDetector:
    """Finds every person's body with the mediapipe wheel's pose detector.

    Args:
        min_confidence: lowest score kept, 0..1 (MediaPipe's Pose uses 0.5).
        num_threads: interpreter threads (1: the perception node shares the machine).

    Raises:
        PeopleError: on a confidence outside [0, 1], or when ``tflite-runtime`` is not
            installed (``make setup`` installs it).
    """

    def __init__(self, min_confidence: float = 0.5, num_threads: int = 1):
        if not 0.0 <= float(min_confidence) <= 1.0:
            raise PeopleError('min_body_confidence must be within [0, 1], got %r' % (min_confidence,))
        try:
            from tflite_runtime.interpreter import Interpreter
        except ImportError as exc:
            raise PeopleError('the body cue needs tflite-runtime (make setup installs it; or set '
                              'body_cue false): %s' % exc) from None
        self.min_confidence = float(min_confidence)
        self._interpreter = Interpreter(model_path(), num_threads=int(num_threads))
        self._interpreter.allocate_tensors()
        self._input = self._interpreter.get_input_details()[0]['index']
        outputs = self._interpreter.get_output_details()
        by_width = {int(d['shape'][-1]): d['index'] for d in outputs}
        self._raw, self._logits = by_width[12], by_width[1]
        self._anchors = ssd_anchors()
        if len(self._anchors) != int(outputs[0]['shape'][1]):
            raise PeopleError('pose detector has %d anchors, the decoder expects %d'
                              % (int(outputs[0]['shape'][1]), len(self._anchors)))

    def close(self) -> None:
        """Releases the interpreter."""
        self._interpreter = None

    def detect(self, image_bgr: np.ndarray) -> List[BodyDetection]:
        """Returns a list of :class:`BodyDetection`, best score first.

        Like the face detector, the network sees a square: the frame is cut into square
        tiles of its shorter side (:func:`sk_tracking.people.boxes.square_tiles`), each
        scaled to 224x224, and the people found in them merged.
        """
        height, width = image_bgr.shape[:2]
        found = []
        for x0, y0, side in square_tiles(width, height):
            found.extend(self._detect_tile(image_bgr[y0:y0 + side, x0:x0 + side], x0, y0))
        return suppress(found)

    def _detect_tile(self, tile, x_offset, y_offset):
        import cv2
        side = tile.shape[0]
        rgb = cv2.cvtColor(cv2.resize(tile, (INPUT_SIZE, INPUT_SIZE), interpolation=cv2.INTER_AREA),
                           cv2.COLOR_BGR2RGB)
        # The network takes RGB scaled to [-1, 1].
        tensor = (rgb.astype(np.float32) / 127.5 - 1.0)[np.newaxis]
        self._interpreter.set_tensor(self._input, tensor)
        self._interpreter.invoke()
        raw = self._interpreter.get_tensor(self._raw)[0]
        logits = self._interpreter.get_tensor(self._logits)[0, :, 0]
        found = []
        for score, keypoints in decode(raw, logits, self._anchors, self.min_confidence):
            pixels = keypoints * side + (x_offset, y_offset)
            if not upright(pixels):
                continue
            found.append(BodyDetection(body_box(pixels), score, pixels))
        return found
