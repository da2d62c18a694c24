"""The simulator's scene: the PyBullet world with the robots its configuration asks for,
stepped to another node's /clock, and built again from scratch when that clock starts over."""

import time

from sk_tracking.sim.arm import Arm
from sk_tracking.sim.clock_follower import HOLD, RESET, ClockFollower
from sk_tracking.sim.base import DiffDriveBase
from sk_tracking.sim.world import SimWorld


class SimScene:
    """A world with the Husky base and / or the xarm6, as a :class:`SimulatorConfig` says.

    Following /clock the base's command timeout counts in simulated time; otherwise on the
    monotonic wall clock.

    Args:
        config: a :class:`sk_tracking.sim.config.SimulatorConfig`.

    Attributes:
        world: the :class:`SimWorld`.
        base: the :class:`DiffDriveBase`, or None.
        arm: the :class:`Arm`, or None.
        clock: the :class:`ClockFollower` that :meth:`follow_clock` asks.
    """

    def __init__(self, config):
        self.config = config
        self.world = self.base = self.arm = None
        self.clock = ClockFollower(config.time_step_s)
        self._build()

    def _build(self):
        config = self.config
        self.world = SimWorld(config.time_step_s)
        self.base = DiffDriveBase(self.world, cmd_timeout_s=config.cmd_timeout_s,
                                  max_linear_mps=config.max_linear_mps,
                                  max_angular_radps=config.max_angular_radps,
                                  clock=None if config.follow_clock else time.monotonic) if config.base else None
        self.arm = Arm(self.world) if config.arm else None

    def reset(self):
        """Everything back to its start: a new world at time 0, the base at its start pose
        with no command, the arm at its start targets with no trajectory.

        The scene is built again rather than its bodies moved back: the controllers'
        state (the base's PI loops and watchdog, the arm's trajectory) and PyBullet's
        contact caches all start over with it, as in a freshly started simulator.
        """
        self.world.close()
        self._build()

    def follow_clock(self, clock_s):
        """Steps the physics to the clock time ``clock_s`` (a /clock message), resetting
        the scene first when the clock started over (:mod:`sk_tracking.sim.clock_follower`).

        Returns:
            The :class:`~sk_tracking.sim.clock_follower.Follow`: STEP (stepped), RESET
            (reset, then at time 0) or HOLD (the clock is a little behind: nothing done,
            nothing to acknowledge).
        """
        follow = self.clock.follow(clock_s, self.world.time_s)
        if follow.action == RESET:
            self.reset()
        if follow.action != HOLD:
            self.world.run_until(follow.time_s)
        return follow

    def close(self):
        self.world.close()
