"""REP 155 (ROS4HRI) bodies without ROS: ids, per-body topic bookkeeping, 2D skeletons, boxes.

- :class:`BodyIds` hands out body ids that stay unique across restarts of the publisher:
  a random prefix of five lowercase letters drawn once per run, then a counter
  (``kqzra1``, ``kqzra2``, ...), so a tool that remembers ``/humans/bodies/kqzra1`` from
  an earlier run never mistakes a new person for that one.
- :class:`BodyTopicBook` says when a body's own topics (``<ns>/<id>/roi``, ...) are to be
  created and when removed: created the first frame the id is tracked, removed once it
  has been gone ``forget_after_s``, and never more than ``max_bodies`` at a time (the
  longest gone go first), so many people over a long run leak no publishers.
- :func:`coco18` turns MediaPipe's 33 full-frame pose landmarks into the 18 keypoints of
  REP 155's ``Skeleton2D`` (OpenPose COCO order).
- :func:`pixel_roi` clips a box to the image, in whole pixels (sensor_msgs/RegionOfInterest).
- :func:`hri_config` reads the node's parameters for all this.
"""

import collections
import re
import secrets
import string
from typing import Any, Callable, Dict, Iterable, List, Optional, Tuple

import numpy as np

from sk_tracking.core.declarations import Declaration, Parameter
from sk_tracking.core.errors import ConfigurationError
from sk_tracking.perception.landmarks import Pose

#: Letters in a run's id prefix (as ROS4HRI's own ids).
PREFIX_LETTERS = 5
PREFIX_PATTERN = re.compile(r'^[a-z]{%d}$' % PREFIX_LETTERS)


class HriError(ConfigurationError):
    """A bad setting of the REP 155 outputs."""


def random_prefix(letters: int = PREFIX_LETTERS) -> str:
    """``letters`` random lowercase letters from the operating system's entropy."""
    return ''.join(secrets.choice(string.ascii_lowercase) for _ in range(letters))


class BodyIds:
    """Body ids for one run: ``<prefix><n>``, n counting from 1, never reused.

    Args:
        prefix: five lowercase letters; None draws a random one (each run its own).
    """

    def __init__(self, prefix: Optional[str] = None):
        prefix = random_prefix() if prefix is None else prefix
        if not PREFIX_PATTERN.match(prefix):
            raise HriError('body id prefix must be %d lowercase letters, got %r' % (PREFIX_LETTERS, prefix))
        self.prefix = prefix
        self._count = 0

    def __call__(self) -> str:
        """The next id."""
        self._count += 1
        return '%s%d' % (self.prefix, self._count)


Change = collections.namedtuple('Change', ['added', 'removed'])
Change.__doc__ = """Ids whose topics are to be created (``added``) and removed (``removed``), both sorted."""


class BodyTopicBook:
    """Which bodies have their own topics, frame by frame (see the module docstring).

    Args:
        forget_after_s: an id not tracked for this long loses its topics (> 0).
        max_bodies: at most this many ids keep topics (>= 1); past it the one gone the
            longest (then the oldest) loses them first, even before ``forget_after_s``.
    """

    def __init__(self, forget_after_s: float = 10.0, max_bodies: int = 20):
        if not forget_after_s > 0:
            raise HriError('forget_after_s must be > 0, got %r' % (forget_after_s,))
        if int(max_bodies) != max_bodies or max_bodies < 1:
            raise HriError('max_bodies must be a whole number >= 1, got %r' % (max_bodies,))
        self.forget_after_s = float(forget_after_s)
        self.max_bodies = int(max_bodies)
        self._last_s: Dict[str, float] = {}   # id -> clock seconds it was last tracked
        self._order: Dict[str, int] = {}      # id -> when its topics were created (a counter)
        self._created = 0

    @property
    def ids(self) -> List[str]:
        """Ids that have topics now, sorted."""
        return sorted(self._last_s)

    def update(self, tracked_ids: Iterable[str], now_s: float) -> Change:
        """Notes the ids tracked in this frame; returns the :class:`Change` to make.

        A clock that went backwards (a replay started again) counts as no time passing.
        """
        tracked_ids = list(tracked_ids)
        added = []
        for body_id in tracked_ids:
            if body_id not in self._last_s:
                added.append(body_id)
                self._created += 1
                self._order[body_id] = self._created
            self._last_s[body_id] = now_s
        tracked = set(tracked_ids)
        removed = [i for i, t in self._last_s.items() if i not in tracked and now_s - t >= self.forget_after_s]
        for body_id in removed:
            self._drop(body_id)
        if len(self._last_s) > self.max_bodies:
            # Longest gone first; among those tracked now, the oldest first.
            ranked = sorted(self._last_s, key=lambda i: (i in tracked, self._last_s[i], self._order[i]))
            for body_id in ranked[:len(self._last_s) - self.max_bodies]:
                self._drop(body_id)
                if body_id in added:
                    added.remove(body_id)
                else:
                    removed.append(body_id)
        return Change(sorted(added), sorted(removed))

    def clear(self) -> List[str]:
        """Every id loses its topics (the source ended); returns them, sorted."""
        gone = self.ids
        self._last_s.clear()
        self._order.clear()
        return gone

    def _drop(self, body_id: str) -> None:
        del self._last_s[body_id]
        del self._order[body_id]


#: REP 155's Skeleton2D keypoints (OpenPose COCO order) as MediaPipe pose landmarks;
#: NECK (index 1) is the midpoint of the shoulders.
COCO18 = (Pose.NOSE, None, Pose.RIGHT_SHOULDER, Pose.RIGHT_ELBOW, Pose.RIGHT_WRIST,
          Pose.LEFT_SHOULDER, Pose.LEFT_ELBOW, Pose.LEFT_WRIST, Pose.RIGHT_HIP, Pose.RIGHT_KNEE,
          Pose.RIGHT_ANKLE, Pose.LEFT_HIP, Pose.LEFT_KNEE, Pose.LEFT_ANKLE, Pose.LEFT_EYE,
          Pose.RIGHT_EYE, Pose.LEFT_EAR, Pose.RIGHT_EAR)
NECK = 1


def coco18(pose: Any) -> np.ndarray:
    """The 18 Skeleton2D keypoints of one person.

    Args:
        pose: (33, 4) MediaPipe pose landmarks (x, y normalised to the *full* image, z,
            visibility).

    Returns:
        (18, 3) float array of x, y clipped to [0, 1] and the confidence c (visibility
        clipped to [0, 1]; the neck's is the lower of the shoulders').
    """
    pose = np.asarray(pose, dtype=np.float64)
    if pose.shape != (len(Pose), 4):
        raise ValueError('pose landmarks must be (%d, 4), got %s' % (len(Pose), pose.shape))
    out = np.zeros((len(COCO18), 3))
    for i, landmark in enumerate(COCO18):
        if landmark is not None:
            out[i] = pose[landmark, (0, 1, 3)]
    shoulders = pose[[Pose.LEFT_SHOULDER, Pose.RIGHT_SHOULDER]]
    out[NECK, :2] = shoulders[:, :2].mean(axis=0)
    out[NECK, 2] = shoulders[:, 3].min()
    return np.clip(np.nan_to_num(out), 0.0, 1.0)


def pixel_roi(box: Any, width: int, height: int) -> Tuple[int, int, int, int]:
    """(x_offset, y_offset, width, height) of ``box`` clipped to a ``width`` x ``height`` image.

    Whole pixels, always inside the image, width and height at least 1.
    """
    x0 = int(min(max(0, np.floor(box.x)), width - 1))
    y0 = int(min(max(0, np.floor(box.y)), height - 1))
    x1 = int(min(width, max(x0 + 1, np.ceil(box.x + box.w))))
    y1 = int(min(height, max(y0 + 1, np.ceil(box.y + box.h))))
    return x0, y0, x1 - x0, y1 - y0


#: The REP 155 outputs' parameters.
HRI_PARAMETERS = Declaration('hri', [
    Parameter('bodies_ns', 'topic', 'humans/bodies', "REP 155's namespace of the bodies' topics"),
    Parameter('body_topics_timeout_s', 'number', 10.0, "a body not tracked this long loses its own topics",
              minimum=0.0, maximum=3600.0, above=True, unit='s'),
    Parameter('max_body_topics', 'integer', 20, 'at most this many bodies have topics (the longest gone go first)',
              minimum=1, maximum=1000),
])

HriConfig = collections.namedtuple('HriConfig', ['bodies_ns', 'forget_after_s', 'max_bodies'])
HriConfig.__doc__ = """The REP 155 outputs' settings (see :data:`HRI_PARAMETERS`)."""


def hri_config(lookup: Callable[[str], Any]) -> HriConfig:
    """Reads :data:`HRI_PARAMETERS`: ``bodies_ns``, ``body_topics_timeout_s`` and ``max_body_topics``.

    Raises:
        ParameterError: naming the bad parameter.
    """
    v = HRI_PARAMETERS.read(lookup)
    return HriConfig(bodies_ns=v.bodies_ns, forget_after_s=v.body_topics_timeout_s, max_bodies=v.max_body_topics)
