"""Hand following with a pan-tilt camera: hand centre -> joint targets.

Conventions: pan is positive to the left (counter-clockwise seen from above, REP 103),
tilt positive upwards, both in radians. A hand right of the image centre therefore
needs a smaller pan, a hand above the centre a larger tilt.

The follower turns the hand's offset from the image centre (in half-image units, -1..1)
into joint *speeds* with one :class:`sk_tracking.control.pid.PID` per axis (output limited to
``max_speed_rps``) and integrates them into targets clamped to the joint limits, so the
targets never leave the limits whatever the gains. The simulated pan-tilt is
:mod:`sk_tracking.sim.pan_tilt`.
"""

import collections
from typing import Any, Dict, Optional, Sequence, Tuple

import numpy as np

from sk_tracking.control.pid import PID, check_gains
from sk_tracking.core.errors import ConfigurationError
from sk_tracking.core.tuning import check_names
from sk_tracking.perception.landmarks import Hand

#: The highest gain live tuning offers (unless the node started with more:
#: :func:`sk_tracking.control.hand_follower_config.gain_tunables`). The error is
#: in half-image units (at most about 1) and the output is capped at max_speed_rps, so at
#: kp 20 an offset of a few percent already saturates the joint speed: beyond that the
#: axis only switches between full speed left and right.
MAX_TUNED_GAIN = 20.0

#: The gains live tuning changes: ``pan_kp`` ... ``tilt_kd``.
GAIN_NAMES = tuple('%s_%s' % (axis, gain) for axis in ('pan', 'tilt') for gain in ('kp', 'ki', 'kd'))

PAN, TILT = 'pan', 'tilt'

#: Landmarks averaged for the hand centre: the wrist and the four finger MCPs (the palm).
PALM = (Hand.WRIST, Hand.INDEX_FINGER_MCP, Hand.MIDDLE_FINGER_MCP, Hand.RING_FINGER_MCP, Hand.PINKY_MCP)

JointLimits = collections.namedtuple('JointLimits', ['pan_min', 'pan_max', 'tilt_min', 'tilt_max'])

#: The pan-tilt's joint limits (rad) by parameter name, lower then upper of each joint, as
#: urdf/pan_tilt.urdf has them.
LIMIT_DEFAULTS = (('pan_min', -1.57), ('pan_max', 1.57), ('tilt_min', -0.5), ('tilt_max', 0.8))

#: The default names of the pan and the tilt joint (urdf/pan_tilt.urdf).
JOINT_NAMES = ('pan_joint', 'tilt_joint')


class PanTiltError(ConfigurationError):
    """Raised on bad limits or follower settings."""


def hand_centre_px(hand: Any, width: float, height: float) -> Tuple[float, float]:
    """The palm centre of a (21, >=2) normalised hand, in pixels (x, y)."""
    pts = np.asarray(hand, dtype=np.float64)[list(PALM), :2]
    return float(pts[:, 0].mean() * width), float(pts[:, 1].mean() * height)


def check_limits(limits: Sequence[float]) -> JointLimits:
    """Returns ``limits`` as JointLimits after checking min < max (raises PanTiltError)."""
    limits = JointLimits(*[float(v) for v in limits])
    if not (limits.pan_min < limits.pan_max and limits.tilt_min < limits.tilt_max):
        raise PanTiltError('joint limits need pan_min < pan_max and tilt_min < tilt_max, got %s' % (limits,))
    return limits


def clamp(value: float, low: float, high: float) -> float:
    """``value`` within [low, high]."""
    return max(low, min(high, value))


class PanTiltFollower:
    """Keeps the hand in the image centre.

    Args:
        pan_pid, tilt_pid: :class:`PID` per axis, error in half-image units -> rad/s.
        limits: JointLimits (rad).
        home: (pan, tilt) start targets (rad), inside the limits.
        deadband: offsets below this (half-image units) count as centred.

    Raises:
        PanTiltError: on bad limits or a home outside them.
    """

    def __init__(self, pan_pid: PID, tilt_pid: PID, limits: Sequence[float], home: Tuple[float, float] = (0.0, 0.0),
                 deadband: float = 0.02):
        self.limits = check_limits(limits)
        if not (self.limits.pan_min <= home[0] <= self.limits.pan_max
                and self.limits.tilt_min <= home[1] <= self.limits.tilt_max):
            raise PanTiltError('home %s is outside the joint limits %s' % (tuple(home), self.limits))
        if not 0.0 <= deadband < 1.0:
            raise PanTiltError('deadband must be within [0, 1), got %r' % (deadband,))
        self.pan_pid, self.tilt_pid = pan_pid, tilt_pid
        self.deadband = float(deadband)
        self.target = [float(home[0]), float(home[1])]

    def gains(self) -> Dict[str, float]:
        """dict ``pan_kp`` ... ``tilt_kd`` -> the gain in force."""
        out: Dict[str, float] = {}
        for axis, pid in (('pan', self.pan_pid), ('tilt', self.tilt_pid)):
            out.update(zip(('%s_kp' % axis, '%s_ki' % axis, '%s_kd' % axis), pid.gains))
        return out

    def tune(self, **changes: float) -> Dict[str, float]:
        """Changes PID gains while it runs (names of :data:`GAIN_NAMES`); returns :meth:`gains`.

        The targets stay inside the joint limits and the speeds inside max_speed_rps
        whatever the gains. The caller serialises this with :meth:`update`.

        Raises:
            sk_tracking.core.tuning.TuningError: an unknown name.
            sk_tracking.control.pid.PIDError: a negative or non-finite gain; nothing
                is changed on either axis.
        """
        check_names(changes, GAIN_NAMES)
        wanted = dict(self.gains(), **changes)
        check_gains(wanted)  # both axes before either changes: a bad tilt gain leaves pan as it was
        for axis, pid in (('pan', self.pan_pid), ('tilt', self.tilt_pid)):
            pid.tune(*[wanted['%s_%s' % (axis, g)] for g in ('kp', 'ki', 'kd')])
        return self.gains()

    def update(self, centre_px: Optional[Tuple[float, float]], width: float, height: float,
               dt_s: float) -> Tuple[float, float]:
        """New (pan, tilt) targets after seeing the hand at ``centre_px`` for ``dt_s`` seconds.

        Args:
            centre_px: (x, y) hand centre in pixels, or None when no hand: the targets
                hold (the pan-tilt stops) and the PID memories are cleared.
            width, height: image size in pixels.
        """
        if centre_px is None:
            self.pan_pid.reset()
            self.tilt_pid.reset()
            return self.target[0], self.target[1]
        # Offsets in half-image units: +x is the hand right of centre, +y above it.
        dx = (centre_px[0] - width / 2.0) / (width / 2.0)
        dy = (height / 2.0 - centre_px[1]) / (height / 2.0)
        dx = 0.0 if abs(dx) < self.deadband else dx
        dy = 0.0 if abs(dy) < self.deadband else dy
        pan_speed = self.pan_pid.update(-dx, dt_s)  # hand to the right: turn right (pan down)
        tilt_speed = self.tilt_pid.update(dy, dt_s)
        lim = self.limits
        self.target[0] = clamp(self.target[0] + pan_speed * dt_s, lim.pan_min, lim.pan_max)
        self.target[1] = clamp(self.target[1] + tilt_speed * dt_s, lim.tilt_min, lim.tilt_max)
        return self.target[0], self.target[1]
