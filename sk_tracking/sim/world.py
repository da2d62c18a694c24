"""The PyBullet world: one headless physics client with a ground plane and gravity."""

import pybullet
import pybullet_data

DEFAULT_TIME_STEP_S = 1.0 / 240.0  # PyBullet's own default; its contact model is tuned for it


class SimWorld:
    """A headless (``p.DIRECT``) physics world that owns its client.

    Args:
        time_step_s: physics step in seconds (> 0).

    Attributes:
        client: the PyBullet client id, passed to the robots.
        time_s: simulated seconds since start.
    """

    def __init__(self, time_step_s=DEFAULT_TIME_STEP_S):
        if not time_step_s > 0:
            raise ValueError('time_step_s must be > 0, got %r' % (time_step_s,))
        self.time_step_s = float(time_step_s)
        self.client = pybullet.connect(pybullet.DIRECT)
        pybullet.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        pybullet.setGravity(0, 0, -9.81, physicsClientId=self.client)
        pybullet.setTimeStep(self.time_step_s, physicsClientId=self.client)
        self.plane = pybullet.loadURDF('plane.urdf', physicsClientId=self.client)
        self.time_s = 0.0
        self.steps = 0
        self._robots = []

    def add(self, robot):
        """Registers a robot whose ``update(time_s, dt_s)`` runs before every step; returns it."""
        self._robots.append(robot)
        return robot

    def step(self, n=1):
        """Advances the physics by ``n`` steps, updating every robot's controllers first."""
        for _ in range(n):
            for robot in self._robots:
                robot.update(self.time_s, self.time_step_s)
            pybullet.stepSimulation(physicsClientId=self.client)
            self.steps += 1
            self.time_s = self.steps * self.time_step_s  # from the count: no float drift

    def run_for(self, seconds):
        """Advances the physics by ``seconds`` of simulated time."""
        self.step(max(1, int(round(seconds / self.time_step_s))))

    def run_until(self, time_s):
        """Advances the physics to the step nearest ``time_s`` (simulated seconds since start).

        Never steps backwards. A clock that follows another's (/clock) calls this with
        each new time, so the same sequence of times gives the same physics whatever the
        wall-clock spacing of the calls.

        Returns:
            The number of steps taken.
        """
        n = int(round(time_s / self.time_step_s)) - self.steps
        if n > 0:
            self.step(n)
        return max(0, n)

    def close(self):
        if self.client is not None and pybullet.isConnected(self.client):
            pybullet.disconnect(self.client)
        self.client = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
