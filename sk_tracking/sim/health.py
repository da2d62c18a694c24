"""The simulator's health for /diagnostics, without ROS: rates, last command age, moving or stopped."""

import time

from sk_tracking.core.health import OK, WARN, EventRate, Status, format_age

#: Lagging this far behind the requested real-time factor is a WARN (the node also logs it).
BEHIND_WARN_S = 1.0


class SimulatorHealth:
    """Counts what the simulator takes and publishes, and describes it as a Status.

    The node ticks :attr:`commands` for every base command taken and :attr:`states` for
    every odometry / joint-state publication, and sets :attr:`behind_s` (how far the
    physics lags behind the requested real-time factor, 0 when on time).

    Args:
        clock: wall-clock monotonic seconds (rates and ages mean the same in video time).
    """

    def __init__(self, clock=time.monotonic):
        self._clock = clock
        self.commands = EventRate(clock=clock)
        self.states = EventRate(clock=clock)
        self.behind_s = 0.0
        self._sample = None  # (wall s, simulated s) at the previous status
        self._factor = None

    def status(self, sim_time_s, command):
        """The simulator's Status.

        Args:
            sim_time_s: the physics time, s.
            command: (linear_mps, angular_radps) the base follows (zero once its command
                timed out), or None without a base.

        OK normally; WARN while the physics is more than :data:`BEHIND_WARN_S` behind
        real time. Values: moving/stopped, the command, the simulated time, the measured
        real-time factor (simulated seconds per wall second since the previous status),
        the state and command rates and the last command's age.
        """
        now = self._clock()
        if self._sample is not None and now > self._sample[0]:
            # A reset (the /clock it follows started over) takes the physics back to 0:
            # no factor across it, rather than a negative one.
            self._factor = (sim_time_s - self._sample[1]) / (now - self._sample[0]) \
                if sim_time_s >= self._sample[1] else None
        self._sample = (now, sim_time_s)
        moving = command is not None and tuple(command) != (0.0, 0.0)
        level, message = OK, ('moving' if moving else 'stopped') if command is not None else 'arm only'
        if self.behind_s > BEHIND_WARN_S:
            level, message = WARN, '%s; %.1f s behind real time' % (message, self.behind_s)
        linear, angular = command if command is not None else (0.0, 0.0)
        values = [('state', 'moving' if moving else 'stopped'), ('linear_mps', '%g' % linear),
                  ('angular_radps', '%g' % angular), ('sim_time_s', '%.3f' % sim_time_s),
                  ('real_time_factor', '' if self._factor is None else '%.2f' % self._factor),
                  ('state_rate_hz', '%.1f' % self.states.rate_hz()),
                  ('command_rate_hz', '%.1f' % self.commands.rate_hz()),
                  ('last_command_age_s', format_age(self.commands.age_s())),
                  ('behind_real_time_s', '%.2f' % self.behind_s)]
        return Status(level, message, values)
