"""Fall detection, the sway motion and the alarm pattern (the ROS 2 MediaPipe manual's 9.5).

The manual's rule: the mean pixel height of the body landmarks, taken in windows of
three frames, is compared with the image height minus a margin (120 px); two or three
low frames in a window mean a fall, one or none mean the person is up. Low alone also
fires for a person sitting on the floor near the camera, and a person lying across the
image seen from a camera at body height is not low at all, so the torso's tilt from
vertical (shoulder midpoint over hip midpoint) is checked too:

- low and tilted more than ``tilted_deg``: fallen (sitting stays upright, so it is not);
- tilted more than ``lying_deg``: fallen wherever the body is in the image.
"""

import collections

import numpy as np

from sk_tracking.perception.landmarks import Pose
from sk_tracking.rules.body import BodyRuleError, pixel_points


def torso_tilt_deg(points):
    """Angle of the torso from upright, in degrees (0 upright, 90 lying, 180 upside down).

    Args:
        points: (33, 2) pixel points (y downwards).
    """
    shoulders = (points[Pose.LEFT_SHOULDER] + points[Pose.RIGHT_SHOULDER]) / 2.0
    hips = (points[Pose.LEFT_HIP] + points[Pose.RIGHT_HIP]) / 2.0
    dx, dy = shoulders - hips
    if dx == 0 and dy == 0:
        return float('nan')
    return float(np.degrees(np.arctan2(abs(dx), -dy)))


_TORSO = (Pose.LEFT_SHOULDER, Pose.RIGHT_SHOULDER, Pose.LEFT_HIP, Pose.RIGHT_HIP)


class FallDetector:
    """Windowed fall decision.

    Args:
        margin_px: a frame is "low" when the mean landmark y exceeds height - margin_px.
        window_frames: frames per decision window (manual: 3).
        fall_frames: fallen frames in a window that make it a fall (manual: 2).
        tilted_deg: a low frame counts only if the torso is tilted more than this.
        lying_deg: a frame with the torso tilted more than this counts wherever it is.
        min_visibility: shoulders and hips below this make the torso unknown (not tilted).

    Raises:
        BodyRuleError: on a parameter out of range (the message names it).
    """

    def __init__(self, margin_px=120.0, window_frames=3, fall_frames=2, tilted_deg=35.0,
                 lying_deg=60.0, min_visibility=0.5):
        if margin_px < 0:
            raise BodyRuleError('margin_px must be >= 0, got %r' % margin_px)
        if int(window_frames) != window_frames or window_frames < 1:
            raise BodyRuleError('window_frames must be an integer >= 1, got %r' % window_frames)
        if int(fall_frames) != fall_frames or not 1 <= fall_frames <= window_frames:
            raise BodyRuleError('fall_frames must be an integer within [1, window_frames], got %r' % fall_frames)
        if not 0 <= tilted_deg <= lying_deg <= 180:
            raise BodyRuleError('need 0 <= tilted_deg <= lying_deg <= 180, got %r and %r' % (tilted_deg, lying_deg))
        if not 0.0 <= min_visibility <= 1.0:
            raise BodyRuleError('min_visibility must be within [0, 1], got %r' % min_visibility)
        self.margin_px = float(margin_px)
        self.window_frames = int(window_frames)
        self.fall_frames = int(fall_frames)
        self.tilted_deg = float(tilted_deg)
        self.lying_deg = float(lying_deg)
        self.min_visibility = float(min_visibility)
        self._window = []
        self.fallen = False

    def frame_is_fallen(self, pose, width, height):
        """The per-frame test (before windowing).

        Args:
            pose: (33, 4) normalised landmarks.
            width, height: image size in pixels.
        """
        pose = np.asarray(pose, dtype=np.float64)
        points = pixel_points(pose, width, height)
        low = float(points[:, 1].mean()) > height - self.margin_px
        if min(pose[i, 3] for i in _TORSO) < self.min_visibility:
            return False  # no torso, no tilt: the manual's height rule alone is what sitting trips
        tilt = torso_tilt_deg(points)
        if tilt != tilt:
            return False
        return tilt > self.lying_deg or (low and tilt > self.tilted_deg)

    def update(self, pose, width, height):
        """Feeds one frame; the state changes only when a window completes.

        Args:
            pose: (33, 4) normalised landmarks, or None when nobody is seen (a frame
                that is not fallen: nobody lying in view).

        Returns:
            bool: whether the person is currently considered fallen.
        """
        self._window.append(pose is not None and self.frame_is_fallen(pose, width, height))
        if len(self._window) >= self.window_frames:
            self.fallen = sum(self._window) >= self.fall_frames
            self._window = []
        return self.fallen

    def reset(self):
        self._window = []
        self.fallen = False


class Sway:
    """The manual's reminder motion: forward and back at ``speed_mps``, alternating.

    Driven by time (no sleeping): :meth:`linear_x` is asked with the current time.

    Args:
        speed_mps: linear speed of each half (manual: 0.2 m/s), > 0.
        half_period_s: how long each direction lasts (manual: 0.2 s), > 0.
    """

    def __init__(self, speed_mps=0.2, half_period_s=0.2):
        if not speed_mps > 0:
            raise BodyRuleError('speed_mps must be > 0, got %r' % speed_mps)
        if not half_period_s > 0:
            raise BodyRuleError('half_period_s must be > 0, got %r' % half_period_s)
        self.speed_mps = float(speed_mps)
        self.half_period_s = float(half_period_s)
        self._start_s = None

    def linear_x(self, now_s, active):
        """Linear x speed (m/s) at ``now_s``: +speed, -speed, ... while active, else 0."""
        if not active:
            self._start_s = None
            return 0.0
        if self._start_s is None:
            self._start_s = now_s
        half = int((now_s - self._start_s) // self.half_period_s)
        return self.speed_mps if half % 2 == 0 else -self.speed_mps


AlarmPattern = collections.namedtuple('AlarmPattern', ['frequency_hz', 'on_time_s', 'off_time_s', 'repeat'])
AlarmPattern.__doc__ = """A buzzer pattern: tone frequency, on and off times, repetitions (0: until stopped)."""

#: The manual's continuous "fallen" beep (1000 Hz, 0.1 s on, 0.1 s off, repeated).
FALL_ALARM = AlarmPattern(1000.0, 0.1, 0.1, 0)
#: The manual's single beep when the person is up again (1900 Hz, 0.2 s).
CLEAR_BEEP = AlarmPattern(1900.0, 0.2, 0.01, 1)


def parse_alarm_pattern(values, name='alarm'):
    """An AlarmPattern from a mapping with frequency_hz, on_time_s, off_time_s, repeat.

    Raises:
        BodyRuleError: naming the field at fault.
    """
    if not isinstance(values, dict):
        raise BodyRuleError('%s must be a mapping with frequency_hz, on_time_s, off_time_s, repeat' % name)
    out = {}
    for field in AlarmPattern._fields:
        if field not in values:
            raise BodyRuleError('%s.%s is missing' % (name, field))
        try:
            v = float(values[field])
        except (TypeError, ValueError):
            raise BodyRuleError('%s.%s must be a number, got %r' % (name, field, values[field])) from None
        if v < 0 or v != v:
            raise BodyRuleError('%s.%s must be >= 0, got %r' % (name, field, values[field]))
        out[field] = v
    if out['frequency_hz'] <= 0:
        raise BodyRuleError('%s.frequency_hz must be > 0' % name)
    if int(out['repeat']) != out['repeat']:
        raise BodyRuleError('%s.repeat must be an integer' % name)
    out['repeat'] = int(out['repeat'])
    return AlarmPattern(**out)
