"""The wall-clock backstop: robot control stops when no gesture came for sync_timeout_s of
wall time, even when its own clock (ROS time in video time) stands still."""

import pytest

from sk_tracking.control.robot_control import ZERO, RobotControl
from sk_tracking.control.robot_control_config import robot_control_config
from sk_tracking.control.watchdog import Backstop
from sk_tracking.core.params import MISSING, ParameterError


class FakeClock:
    def __init__(self, now=100.0):
        self.now = now

    def __call__(self):
        return self.now


def stalled_video_time(**kwargs):
    """Robot control whose ROS clock we move by hand, with a separate wall clock."""
    ros, wall, published = FakeClock(), FakeClock(5000.0), []
    kwargs.setdefault('max_linear_accel_mps2', 5.0)
    rc = RobotControl(published.append, linear_speed_mps=0.3, sync_timeout_s=2.0, stop_repeats=3, clock=ros,
                      wall_clock=wall, **kwargs)
    for _ in range(10):  # driving: gestures at their frame times, 20 frames/s
        ros.now += 0.05
        wall.now += 0.05
        rc.apply_gesture('GO', 'GO', now=ros.now)
        rc.publish_once_in_cmd_vel(ros.now)
    assert published[-1].linear_mps > 0
    return rc, ros, wall, published


def test_a_stalled_clock_still_stops_the_base_after_sync_timeout_s_of_wall_time():
    rc, ros, wall, published = stalled_video_time()
    # /clock stops: ROS time stands still, so the watchdog never expires.
    for _ in range(int(1.9 / 0.05)):
        wall.now += 0.05
        assert not rc.check_backstop()
        rc.publish_once_in_cmd_vel(ros.now)
    assert published[-1].linear_mps > 0 and rc.moving  # before sync_timeout_s: still driving
    wall.now += 0.2
    assert rc.check_backstop()
    assert published[-1] == ZERO and not rc.moving
    assert rc.stop_reason == 'no gesture for 2.0 s of wall time'


def test_the_backstop_sends_stop_repeats_zeros_one_period_apart_then_stays_silent():
    rc, ros, wall, published = stalled_video_time()
    wall.now += 2.1
    sent = []
    for _ in range(40):
        sent.append(rc.check_backstop())
        wall.now += 0.05
    assert sent[0] and sent.count(True) == 3 and not any(sent[8:]), sent  # then silent
    assert all(v == ZERO for v in published[-3:])


def test_the_next_gesture_drives_again_after_a_backstop_stop():
    rc, ros, wall, published = stalled_video_time()
    wall.now += 2.1
    assert rc.check_backstop()
    ros.now += 0.05
    wall.now += 0.05
    rc.apply_gesture('GO', 'GO', now=ros.now)
    assert rc.moving and not rc.check_backstop()


def test_gestures_arriving_keep_the_backstop_quiet_whatever_the_clock():
    rc, ros, wall, _ = stalled_video_time()
    for _ in range(100):  # 5 s of wall time, gestures stamped with a frozen clock
        wall.now += 0.05
        rc.apply_gesture('GO', 'GO', now=ros.now)
        assert not rc.check_backstop()


def test_a_stopped_base_sends_nothing_from_the_backstop():
    ros, wall, published = FakeClock(), FakeClock(), []
    rc = RobotControl(published.append, sync_timeout_s=1.0, clock=ros, wall_clock=wall)
    wall.now += 5.0
    assert not rc.check_backstop() and published == []


def test_backstop_alone():
    wall = FakeClock(0.0)
    stop = Backstop(1.0, repeats=2, period_s=0.1, clock=wall)
    stop.feed()
    wall.now = 0.9
    assert not stop.due(True)
    wall.now = 1.01
    assert stop.due(True) and stop.fired
    wall.now = 1.05
    assert not stop.due(False)  # within the period
    wall.now = 1.12
    assert stop.due(False)
    wall.now = 2.0
    assert not stop.due(False)  # both zeros sent
    stop.feed()
    assert not stop.fired


def test_sync_timeout_s_is_a_parameter_with_a_hard_bound():
    assert robot_control_config(lambda name: MISSING).sync_timeout_s == 10.0
    assert robot_control_config(lambda name: 1.5 if name == 'sync_timeout_s' else MISSING).sync_timeout_s == 1.5
    for value in (float('inf'), float('nan'), 0, 601):
        with pytest.raises(ParameterError, match='parameter sync_timeout_s'):
            robot_control_config(lambda name, v=value: v if name == 'sync_timeout_s' else MISSING)
