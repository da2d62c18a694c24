"""A small PID controller over the simple-pid package (the arm manual's choice).

The wrapper fixes the conventions the followers need: the caller passes the error
(setpoint - measurement) and the time step explicitly, so it runs the same under
rospy timers, simulated time and tests; the output is clamped to ``output_limits``
and the integral does not wind up beyond them (simple-pid clamps its integral term).
"""

import math
from typing import Any, Dict, Mapping, Optional, Tuple, cast

from simple_pid import PID as _SimplePID

from sk_tracking.core.errors import ConfigurationError


class PIDError(ConfigurationError):
    """Raised on bad gains or limits."""


class PID:
    """PID on an error signal with output limits.

    Args:
        kp, ki, kd: gains (>= 0), output units per error unit (per second for ki,
            times seconds for kd).
        output_min, output_max: output limits (output_min < output_max).

    Raises:
        PIDError: on a negative or non-finite gain, or limits in the wrong order.
    """

    def __init__(self, kp: float, ki: float = 0.0, kd: float = 0.0, output_min: float = -1.0,
                 output_max: float = 1.0):
        gains = check_gains({'kp': kp, 'ki': ki, 'kd': kd})
        if not float(output_min) < float(output_max):
            raise PIDError('output_min (%r) must be below output_max (%r)' % (output_min, output_max))
        self.output_limits = (float(output_min), float(output_max))
        # setpoint 0 and input -error: simple-pid's error (setpoint - input) is then ours.
        self._pid = _SimplePID(gains['kp'], gains['ki'], gains['kd'], setpoint=0.0, sample_time=None,
                               output_limits=self.output_limits)

    @property
    def gains(self) -> Tuple[float, ...]:
        """(kp, ki, kd) in force."""
        return tuple(float(g) for g in self._pid.tunings)

    def tune(self, kp: Optional[float] = None, ki: Optional[float] = None,
             kd: Optional[float] = None) -> Tuple[float, ...]:
        """Changes gains while it runs (None keeps one); returns (kp, ki, kd) in force.

        The integral memory is kept: simple-pid sums ``ki * error * dt``, so a new ki
        changes what is added from now on, without a jump in the output.

        Raises:
            PIDError: on a negative or non-finite gain (nothing is changed).
        """
        kp0, ki0, kd0 = self.gains
        gains = check_gains({'kp': kp0 if kp is None else kp, 'ki': ki0 if ki is None else ki,
                              'kd': kd0 if kd is None else kd})
        self._pid.tunings = (gains['kp'], gains['ki'], gains['kd'])
        return self.gains

    def update(self, error: float, dt_s: float) -> float:
        """The control output for ``error`` after ``dt_s`` seconds (> 0).

        Raises:
            PIDError: on a non-positive dt_s or a non-finite error.
        """
        if not dt_s > 0.0:
            raise PIDError('dt_s must be > 0, got %r' % (dt_s,))
        if not math.isfinite(error):
            raise PIDError('error must be finite, got %r' % (error,))
        # With sample_time None simple-pid computes on every call: never its None.
        return float(cast(float, self._pid(-float(error), dt=float(dt_s))))

    def reset(self) -> None:
        """Clears the integral and derivative memory (after the target was lost)."""
        self._pid.reset()


def check_gains(gains: Mapping[str, Any]) -> Dict[str, float]:
    """The gains as floats, if each is a finite number >= 0 (raises PIDError naming the first that is not)."""
    out = {}
    for name, value in gains.items():
        try:
            number = float(value)
        except (TypeError, ValueError, OverflowError):
            number = math.nan
        if isinstance(value, bool) or not (math.isfinite(number) and number >= 0.0):
            raise PIDError('%s must be a finite gain >= 0, got %r' % (name, value))
        out[name] = number
    return out
