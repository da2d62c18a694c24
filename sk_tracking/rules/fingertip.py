"""The manual's fingertip-trajectory game as a state machine (no rospy, no drawing state).

IDLE: the "one" gesture held for more than ``start_frames`` consecutive frames starts
TRACKING with an empty trajectory. TRACKING: every frame's index-fingertip point is
added unless it lies within ``min_step_px`` of the last point added (a still finger
does not pile up points), or the gesture is ``pause_gesture`` (the manual's "two":
move the finger without drawing). "five" clears the trajectory and returns to IDLE.
"""

import math

import numpy as np

from sk_tracking.core.errors import ConfigurationError

IDLE = 'IDLE'
TRACKING = 'TRACKING'


class FingertipConfigError(ConfigurationError):
    """Raised on a bad tracker parameter."""


class FingertipTrajectory:
    """Start, add, de-duplicate and clear fingertip points.

    Args:
        start_frames: "one" must be seen in more than this many consecutive frames (5).
        min_step_px: a point closer than this to the last point is not added, pixels (5).
        start_gesture, clear_gesture, pause_gesture: gesture names ("one", "five", "two";
            pause_gesture "" disables pausing).
        max_points: oldest points are dropped beyond this many (bounded memory).

    Raises:
        FingertipConfigError: on a negative count or distance, or max_points < 2.
    """

    def __init__(self, start_frames=5, min_step_px=5.0, start_gesture='one', clear_gesture='five',
                 pause_gesture='two', max_points=5000):
        if int(start_frames) < 0:
            raise FingertipConfigError('start_frames must be >= 0, got %r' % (start_frames,))
        if not float(min_step_px) >= 0.0:
            raise FingertipConfigError('min_step_px must be >= 0, got %r' % (min_step_px,))
        if int(max_points) < 2:
            raise FingertipConfigError('max_points must be >= 2, got %r' % (max_points,))
        self.start_frames = int(start_frames)
        self.min_step_px = float(min_step_px)
        self.start_gesture = start_gesture
        self.clear_gesture = clear_gesture
        self.pause_gesture = pause_gesture
        self.max_points = int(max_points)
        self.state = IDLE
        self.points = []
        self._count = 0

    def update(self, gesture, tip_px=None):
        """Feeds one frame.

        Args:
            gesture: this frame's gesture name ("" or "none" when nothing matched).
            tip_px: (x, y) index fingertip in pixels, or None when no hand is seen.

        Returns:
            True when the trajectory changed (a point added, started or cleared).
        """
        if gesture == self.clear_gesture:
            changed = bool(self.points) or self.state != IDLE
            self.state, self.points, self._count = IDLE, [], 0
            return changed
        if self.state == IDLE:
            if gesture == self.start_gesture:
                self._count += 1
                if self._count > self.start_frames:
                    self.state, self.points, self._count = TRACKING, [], 0
                    return True
            else:
                self._count = 0
            return False
        if tip_px is None or (self.pause_gesture and gesture == self.pause_gesture):
            return False
        point = (float(tip_px[0]), float(tip_px[1]))
        if self.points and math.dist(point, self.points[-1]) < self.min_step_px:
            return False
        self.points.append(point)
        if len(self.points) > self.max_points:
            del self.points[0]
        return True


def draw_trajectory(image, points, colour=(0, 255, 255), thickness=3):
    """Draws the trajectory as a polyline onto ``image`` (BGR, in place) and returns it."""
    import cv2
    if len(points) >= 2:
        pts = np.round(np.asarray(points)).astype(np.int32).reshape(-1, 1, 2)
        cv2.polylines(image, [pts], False, colour, thickness, cv2.LINE_AA)
    elif points:
        cv2.circle(image, tuple(int(round(v)) for v in points[0]), thickness, colour, -1)
    return image
