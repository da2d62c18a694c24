"""Following another node's clock (``/clock`` of a video-time replay or of ``rosbag play
--clock``): which physics time each clock message asks for, and when the clock started over.

The first clock time is the simulation's time 0. A later time ``t`` asks the physics to
step to ``t - origin``. When ``t`` is earlier than the simulation by more than
:data:`BACKWARD_TOLERANCE_S` (the safety layer's "the clock went back": a bag played
again, a replay restarted) the clock has started a new timeline: the caller puts the
simulation back to its start, and ``t`` becomes the new origin, as tf's buffers clear
themselves on a jump back. Without that, a second ``rosbag play --clock`` found a
simulator that waited for the first play's end time and never moved the base again.
A clock that is only a little behind (less than the tolerance, more than a physics step)
is held: nothing steps and nothing is acknowledged until it passes the simulation's time.
"""

import collections

from sk_tracking.control.watchdog import BACKWARD_TOLERANCE_S

#: What a clock message asks for: step the physics to ``time_s`` (simulated seconds since
#: the origin).
STEP = 'step'
#: The clock started over: reset the simulation to its start, then step to ``time_s`` (0).
RESET = 'reset'
#: The clock is a little behind the simulation: leave it as it is.
HOLD = 'hold'

#: A clock message's meaning: ``action`` (STEP, RESET or HOLD), the physics time to step
#: to (s since the origin), and how far the clock went back (s; 0 unless RESET or HOLD).
Follow = collections.namedtuple('Follow', ['action', 'time_s', 'back_s'])


class ClockFollower:
    """Turns the times of a clock another node publishes into the simulation's own times.

    Args:
        time_step_s: the physics step (> 0): a clock behind the simulation by less than
            one step is on time (the physics stands on the step nearest it).
        back_tolerance_s: how far behind the simulation a clock may be before it counts
            as a new timeline (>= ``time_step_s``).

    Attributes:
        origin_s: the clock time that is the simulation's time 0 (None before the first).
        resets: how many times the clock started over.

    Raises:
        ValueError: a step that is not > 0, or a tolerance below it.
    """

    def __init__(self, time_step_s, back_tolerance_s=BACKWARD_TOLERANCE_S):
        if not time_step_s > 0:
            raise ValueError('time_step_s must be > 0, got %r' % (time_step_s,))
        if not back_tolerance_s >= time_step_s:
            raise ValueError('back_tolerance_s must be >= time_step_s (%g), got %r' % (time_step_s, back_tolerance_s))
        self.time_step_s = float(time_step_s)
        self.back_tolerance_s = float(back_tolerance_s)
        self.origin_s = None
        self.resets = 0

    def follow(self, clock_s, sim_time_s):
        """What the clock time ``clock_s`` asks of a simulation now at ``sim_time_s``.

        Args:
            clock_s: the clock message's time, s.
            sim_time_s: the simulation's time, s since the origin (0 after a reset).

        Returns:
            A :class:`Follow`. On RESET the origin is already ``clock_s``: the caller
            resets the simulation (its time back to 0) and steps to ``time_s`` (0).
        """
        if self.origin_s is None:
            self.origin_s = clock_s  # the first clock is the world's time 0
            return Follow(STEP, 0.0, 0.0)
        back_s = self.origin_s + sim_time_s - clock_s
        if back_s > self.back_tolerance_s:
            self.origin_s = clock_s
            self.resets += 1
            return Follow(RESET, 0.0, back_s)
        if back_s > self.time_step_s:
            return Follow(HOLD, sim_time_s, back_s)
        return Follow(STEP, clock_s - self.origin_s, 0.0)
