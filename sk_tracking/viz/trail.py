"""The base's path as a viewer draws it: a bounded trail of poses from its odometry.

:class:`PathTrail` keeps a pose whenever the base has moved ``min_step_m`` or turned
``min_turn_deg`` since the last kept one, always ends at the newest pose, forgets the
oldest poses past ``max_poses``, and says when the trail is worth publishing again (it
changed and ``publish_period_s`` of the odometry's time has passed). Time running
backwards (a replay started again, a simulator restarted) or a new odometry frame starts
a new trail. The ``odom_path`` node wires it to nav_msgs/Odometry in, nav_msgs/Path out.
Plain Python: no ROS.
"""

import collections
import math

from typing import Deque, List, Optional, Sequence

from sk_tracking.core.declarations import Declaration, Lookup, Parameter
from sk_tracking.core.params import ParameterError

#: One pose: time (s), position (m) and orientation quaternion (x, y, z, w).
Pose = collections.namedtuple('Pose', ['t', 'x', 'y', 'z', 'qx', 'qy', 'qz', 'qw'])

TrailConfig = collections.namedtuple('TrailConfig', ['min_step_m', 'min_turn_deg', 'max_poses',
                                                     'publish_period_s'])


#: The ``odom_path`` node's parameters.
TRAIL_PARAMETERS = Declaration('odom_path', [
    Parameter('min_step_m', 'number', 0.05, 'a pose is kept once the base moved this far', minimum=0.0,
              maximum=10.0, above=True, unit='m'),
    Parameter('min_turn_deg', 'number', 5.0, '... or turned this much', minimum=0.0, maximum=180.0, above=True,
              unit='deg'),
    Parameter('max_poses', 'integer', 2000, 'the longest path (the oldest poses go first)', minimum=2,
              maximum=100000),
    Parameter('publish_rate_hz', 'number', 5.0, "the path goes out at most this often (odometry's time)",
              minimum=0.0, maximum=100.0, above=True, unit='Hz'),
], "the base's path for viewers: odom in, a bounded nav_msgs/Path out")


def trail_config(lookup: Lookup) -> TrailConfig:
    """The ``odom_path`` node's parameters (:data:`TRAIL_PARAMETERS`).

    Args:
        lookup: callable name -> value or MISSING.

    Returns:
        TrailConfig; ``publish_period_s`` is the inverse of ``publish_rate_hz``.

    Raises:
        ParameterError: naming the first bad parameter.
    """
    v = TRAIL_PARAMETERS.read(lookup)
    return TrailConfig(min_step_m=v.min_step_m, min_turn_deg=v.min_turn_deg, max_poses=v.max_poses,
                       publish_period_s=1.0 / v.publish_rate_hz)


def turn_rad(a: Pose, b: Pose) -> float:
    """The angle in radians (0..pi) of the rotation from pose ``a``'s orientation to ``b``'s."""
    dot = abs(a.qx * b.qx + a.qy * b.qy + a.qz * b.qz + a.qw * b.qw)
    norms = math.sqrt((a.qx ** 2 + a.qy ** 2 + a.qz ** 2 + a.qw ** 2) * (b.qx ** 2 + b.qy ** 2 + b.qz ** 2 + b.qw ** 2))
    return 2.0 * math.acos(min(1.0, dot / norms))


class PathTrail:
    """A trail of the base's poses, bounded in length.

    Args:
        config: a :class:`TrailConfig`.
    """

    def __init__(self, config: TrailConfig):
        self.config = config
        self.frame_id: Optional[str] = None
        # The newest pose is always the last one here; it stays as a kept pose once the base
        # has moved min_step_m or turned min_turn_deg from the one before it, else the next
        # pose replaces it.
        self._kept: Deque[Pose] = collections.deque(maxlen=config.max_poses)
        self._head_kept = False
        self._last_t = None      # the newest stamp taken
        self._changed = False
        self._published_t = None

    def update(self, t: float, frame_id: str, pose: Sequence[float]) -> bool:
        """Takes one odometry pose; says whether the trail should be published now.

        Args:
            t: the odometry's stamp in seconds.
            frame_id: the odometry's frame (the trail's frame).
            pose: (x, y, z, qx, qy, qz, qw), metres and a quaternion.

        Returns:
            True when the trail changed since it was last published and either
            ``publish_period_s`` has passed since then or the trail started again.

        Raises:
            ValueError: on a non-finite value or a zero quaternion (the pose is not taken).
        """
        new = Pose(float(t), *(float(v) for v in pose))
        if not all(math.isfinite(v) for v in new) or not any(new[4:]):
            raise ValueError('odometry pose must be finite with a non-zero quaternion, got %r' % (new,))
        if frame_id != self.frame_id or (self._last_t is not None and new.t < self._last_t):
            self.frame_id = frame_id
            self._kept.clear()
            self._published_t = None
        self._last_t = new.t
        if not self._kept:
            self._kept.append(new)
            self._head_kept = True
            self._changed = True
        elif new[1:] != self._kept[-1][1:]:
            if not self._head_kept:
                self._kept.pop()
            anchor = self._kept[-1]
            self._kept.append(new)
            self._head_kept = math.dist(anchor[1:4], new[1:4]) >= self.config.min_step_m or \
                math.degrees(turn_rad(anchor, new)) >= self.config.min_turn_deg
            self._changed = True
        due = self._published_t is None or new.t - self._published_t >= self.config.publish_period_s
        if self._changed and due:
            self._changed = False
            self._published_t = new.t
            return True
        return False

    def poses(self) -> List[Pose]:
        """The trail, oldest first, ending at the newest pose taken (at most ``max_poses``)."""
        return list(self._kept)


__all__ = ['ParameterError', 'PathTrail', 'Pose', 'TrailConfig', 'trail_config', 'turn_rad']
