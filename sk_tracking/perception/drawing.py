"""Drawing landmarks, text and the detector's CLASS/PROB box on frames for the annotated image topics."""

import threading
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import cv2
import numpy as np

from sk_tracking.perception.landmarks import Pose

#: part -> MediaPipe's (start, end) landmark pairs, read once per part.
_CONNECTIONS: Dict[str, Tuple[Tuple[int, int], ...]] = {}

#: BGR colours per part.
PART_COLOURS = {
    'right_hand': (80, 200, 80),
    'left_hand': (80, 80, 230),
    'pose': (230, 160, 60),
    'face': (200, 200, 200),
}


def connections(part: str) -> Tuple[Tuple[int, int], ...]:
    """MediaPipe's landmark connections for a part (pairs of indices)."""
    if part not in _CONNECTIONS:
        if part in ('right_hand', 'left_hand'):
            from mediapipe.python.solutions.hands_connections import HAND_CONNECTIONS as conn
        elif part == 'pose':
            from mediapipe.python.solutions.pose_connections import POSE_CONNECTIONS as conn
        else:
            conn = ()  # the face is drawn as points only
        _CONNECTIONS[part] = tuple(sorted(conn))
    return _CONNECTIONS[part]


def draw_landmarks(image: np.ndarray, landmarks: Mapping[str, Optional[np.ndarray]],
                   min_visibility: float = 0.3) -> np.ndarray:
    """Draws every present part onto ``image`` (in place) and returns it.

    Args:
        image: BGR uint8 array.
        landmarks: dict part -> (n, 4) array of normalised x, y, z, visibility, or None.
        min_visibility: pose landmarks less visible than this are not drawn.
    """
    height, width = image.shape[:2]
    for part, values in landmarks.items():
        if values is None:
            continue
        colour = PART_COLOURS.get(part, (255, 255, 255))
        pts = np.column_stack((values[:, 0] * width, values[:, 1] * height)).round().astype(int)
        visible = values[:, 3] >= min_visibility if part == 'pose' else np.ones(len(values), bool)
        for a, b in connections(part):
            if visible[a] and visible[b]:
                cv2.line(image, tuple(pts[a]), tuple(pts[b]), colour, 2, cv2.LINE_AA)
        radius = 1 if part == 'face' else 3
        for (x, y), vis in zip(pts, visible):
            if vis:
                cv2.circle(image, (int(x), int(y)), radius, colour, -1, cv2.LINE_AA)
    return image


def draw_text_box(image: np.ndarray, lines: Sequence[str], origin: Tuple[float, float] = (10, 10), scale: float = 0.6,
                  fg: Tuple[int, int, int] = (255, 255, 255), bg: Tuple[int, int, int] = (40, 40, 40)) -> Any:
    """Draws lines of text on a filled box whose top-left corner is ``origin`` (pixels)."""
    x, y = int(origin[0]), int(origin[1])
    sizes = [cv2.getTextSize(line, cv2.FONT_HERSHEY_SIMPLEX, scale, 1)[0] for line in lines]
    line_h = max([h for _, h in sizes] + [1]) + 8
    box_w = max([w for w, _ in sizes] + [1]) + 12
    height, width = image.shape[:2]
    x = max(0, min(x, width - box_w))
    y = max(0, min(y, height - line_h * len(lines) - 4))
    cv2.rectangle(image, (x, y), (x + box_w, y + line_h * len(lines) + 4), bg, -1)
    for i, line in enumerate(lines):
        cv2.putText(image, line, (x + 6, y + (i + 1) * line_h - 2), cv2.FONT_HERSHEY_SIMPLEX,
                    scale, fg, 1, cv2.LINE_AA)
    return image


def overlay_anchor(landmarks: Mapping[str, Optional[np.ndarray]], width: int, height: int) -> Tuple[int, int]:
    """Where the original project's report drew its gesture box: beside the left ear, in
    pixels; the top-left corner without a pose.

    Args:
        landmarks: dict part -> (n, 4) array of normalised landmarks, or None.
        width, height: image size in pixels.
    """
    pose = landmarks.get('pose')
    if pose is None:
        return 10, 10
    return int(pose[Pose.LEFT_EAR, 0] * width), int(pose[Pose.LEFT_EAR, 1] * height)


def overlay_lines(result: Any) -> List[str]:
    """The report's two lines, CLASS and PROB, of a detector's answer for a frame.

    Args:
        result: anything with ``name``, ``probability``, ``top_name`` and
            ``top_probability`` (the detector's ``FrameResult``).
    """
    name = result.name or result.top_name or '-'
    return ['CLASS %s' % name, 'PROB %.2f' % (result.probability if result.name else result.top_probability)]


def draw_overlay(image: np.ndarray, result: Any, landmarks: Mapping[str, Optional[np.ndarray]]) -> np.ndarray:
    """Draws the CLASS/PROB box of ``result`` beside the person's left ear onto ``image``
    (BGR, in place) and returns it; orange when a class is recognised, grey when not."""
    height, width = image.shape[:2]
    x, y = overlay_anchor(landmarks, width, height)
    colour = (16, 117, 245) if result.name else (90, 90, 90)  # the report's orange when recognised
    return draw_text_box(image, overlay_lines(result), origin=(x + 10, y - 30), bg=colour)


class DisplayWindow:
    """An OpenCV window owned by one thread, as HighGUI requires."""

    def __init__(self, title: str) -> None:
        self._cv2 = cv2
        self._title = title
        self._lock = threading.Lock()
        self._image: Optional[np.ndarray] = None
        self._stop = False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def show(self, image: np.ndarray) -> None:
        """Hands ``image`` to the window's thread (the newest one wins)."""
        with self._lock:
            self._image = image

    def _run(self) -> None:
        while not self._stop:
            with self._lock:
                image, self._image = self._image, None
            if image is not None:
                self._cv2.imshow(self._title, image)
            self._cv2.waitKey(15)
        self._cv2.destroyWindow(self._title)

    def close(self) -> None:
        """Ends the window's thread (and the window)."""
        self._stop = True
        self._thread.join(timeout=1.0)
