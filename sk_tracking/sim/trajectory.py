"""Joint trajectories as trajectory_msgs/JointTrajectory carries them, sampled in time."""

import math

from sk_tracking.core.errors import DataError


class JointTrajectoryError(DataError):
    """A trajectory cannot be followed. The message says which part is wrong."""


class JointTrajectory:
    """Waypoints (positions at times from start), linearly interpolated.

    Args:
        joint_names: the joints the positions refer to, unique.
        points: sequence of (positions, time_from_start_s); times non-decreasing, >= 0.
        start_positions: the joints' positions when the trajectory starts (the
            interpolation before the first point starts there).
        start_s: the time the trajectory starts, in the caller's clock.

    Raises:
        JointTrajectoryError: no joints or points, repeated names, a point of the wrong
            length or with a value that is not finite, times decreasing or negative.
    """

    def __init__(self, joint_names, points, start_positions, start_s):
        self.joint_names = tuple(joint_names)
        if not self.joint_names:
            raise JointTrajectoryError('trajectory has no joint_names')
        if len(set(self.joint_names)) != len(self.joint_names):
            raise JointTrajectoryError('trajectory repeats a joint name: %s' % ', '.join(self.joint_names))
        if not points:
            raise JointTrajectoryError('trajectory has no points')
        n = len(self.joint_names)
        if len(start_positions) != n:
            raise JointTrajectoryError('start_positions has %d values for %d joints' % (len(start_positions), n))
        self.points = []
        previous_s = 0.0
        for i, (positions, time_s) in enumerate(points):
            positions = tuple(float(v) for v in positions)
            if len(positions) != n:
                raise JointTrajectoryError('point %d has %d positions for %d joints' % (i, len(positions), n))
            if not all(math.isfinite(v) for v in positions):
                raise JointTrajectoryError('point %d has a position that is not a finite number' % i)
            time_s = float(time_s)
            if not math.isfinite(time_s) or time_s < previous_s:
                raise JointTrajectoryError('point %d: time_from_start %g s is before the previous point (%g s)'
                                      % (i, time_s, previous_s))
            previous_s = time_s
            self.points.append((positions, time_s))
        self.start_positions = tuple(float(v) for v in start_positions)
        self.start_s = float(start_s)

    @property
    def duration_s(self):
        return self.points[-1][1]

    def sample(self, now_s):
        """The interpolated positions at ``now_s`` (the last point's once past the end)."""
        t = now_s - self.start_s
        previous, previous_s = self.start_positions, 0.0
        for positions, time_s in self.points:
            if t < time_s:
                span = time_s - previous_s
                f = 0.0 if span <= 0 else max(0.0, (t - previous_s) / span)
                return tuple(a + f * (b - a) for a, b in zip(previous, positions))
            previous, previous_s = positions, time_s
        return self.points[-1][0]
