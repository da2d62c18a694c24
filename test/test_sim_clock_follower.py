"""The simulator following another node's /clock: a clock that starts over (a bag played
again with ``rosbag play --clock``) resets the scene once, and the base drives again."""

import math

import pytest

from sk_tracking.control.watchdog import BACKWARD_TOLERANCE_S
from sk_tracking.core.params import MISSING
from sk_tracking.sim.clock_follower import HOLD, RESET, STEP, ClockFollower
from sk_tracking.sim.config import simulator_config
from sk_tracking.sim.scene import SimScene

STEP_S = 1.0 / 240.0
FPS = 30.0


def scene_config(**params):
    params = dict({'follow_clock': True, 'arm': False}, **params)
    return simulator_config(lambda name: params.get(name, MISSING))


# --- the follower alone ------------------------------------------------------------------

def test_the_first_clock_is_time_0_and_later_ones_step_from_it():
    follower = ClockFollower(STEP_S)
    assert follower.follow(1000.0, 0.0) == (STEP, 0.0, 0.0)
    assert follower.origin_s == 1000.0
    action, time_s, _ = follower.follow(1000.5, 0.0)
    assert action == STEP and time_s == pytest.approx(0.5)
    assert follower.resets == 0


def test_a_clock_behind_by_less_than_a_step_is_on_time():
    follower = ClockFollower(STEP_S)
    follower.follow(10.0, 0.0)
    action, time_s, _ = follower.follow(10.5 - STEP_S / 2, 0.5)  # the physics stands on the nearest step
    assert action == STEP and time_s == pytest.approx(0.5 - STEP_S / 2)


def test_a_clock_a_little_behind_is_held_not_reset():
    follower = ClockFollower(STEP_S)
    follower.follow(10.0, 0.0)
    action, time_s, back_s = follower.follow(10.4, 0.5)
    assert action == HOLD and time_s == 0.5 and back_s == pytest.approx(0.1)
    assert follower.origin_s == 10.0 and follower.resets == 0


def test_a_clock_that_goes_back_past_the_tolerance_starts_a_new_timeline_once():
    follower = ClockFollower(STEP_S)
    follower.follow(1.0, 0.0)
    action, time_s, back_s = follower.follow(1.0, 12.0)  # the bag played again from its start
    assert (action, time_s) == (RESET, 0.0) and back_s == pytest.approx(12.0)
    assert follower.origin_s == 1.0 and follower.resets == 1
    # The next clocks of the new play step on from the new origin: no second reset.
    for k in range(1, 30):
        action, time_s, _ = follower.follow(1.0 + k / FPS, (k - 1) / FPS)
        assert action == STEP and time_s == pytest.approx(k / FPS)
    assert follower.resets == 1


def test_the_tolerance_is_the_safety_layers():
    follower = ClockFollower(STEP_S)
    follower.follow(0.0, 0.0)
    assert follower.follow(5.0 - 0.9 * BACKWARD_TOLERANCE_S, 5.0).action == HOLD
    assert follower.follow(5.0 - 1.1 * BACKWARD_TOLERANCE_S, 5.0).action == RESET


@pytest.mark.parametrize('step_s, tolerance_s', [(0.0, 0.25), (-1.0, 0.25), (0.01, 0.001)])
def test_a_bad_step_or_tolerance_is_refused(step_s, tolerance_s):
    with pytest.raises(ValueError):
        ClockFollower(step_s, tolerance_s)


# --- the scene, as the simulator node drives it ------------------------------------------

def play(scene, start_s, seconds, command=(0.5, 0.0)):
    """One ``rosbag play --clock``: clock messages at 30 frames/s from ``start_s``, each
    followed by the command of that frame (as robot control sends one per gesture)."""
    actions = []
    for k in range(int(round(seconds * FPS)) + 1):
        follow = scene.follow_clock(start_s + k / FPS)
        actions.append(follow.action)
        if follow.action != HOLD:
            scene.base.set_twist(*command)
    return actions


def test_a_second_play_of_the_same_clock_resets_the_scene_and_drives_again():
    scene = SimScene(scene_config())
    try:
        first = play(scene, 1.0, 2.0)
        moved_first = scene.base.odometry().x_m
        assert moved_first > 0.5, 'the first play should drive the base forward'
        assert RESET not in first
        second = play(scene, 1.0, 2.0)
        # Exactly one reset, on the first clock of the second play; then it steps on.
        assert second[0] == RESET and second.count(RESET) == 1 and scene.clock.resets == 1
        assert set(second[1:]) == {STEP}
        odom = scene.base.odometry()
        assert odom.x_m == pytest.approx(moved_first, abs=0.02), 'the second play drives the same way again'
        assert scene.world.time_s == pytest.approx(2.0, abs=STEP_S)
    finally:
        scene.close()


def test_a_reset_puts_everything_back_to_its_start():
    scene = SimScene(scene_config(arm=True))
    try:
        scene.follow_clock(0.0)
        scene.base.set_twist(0.5, 1.0)
        scene.arm.set_targets({'joint1': 1.0})
        scene.follow_clock(1.5)  # the command times out after 0.5 s of it
        moved = scene.base.odometry()
        assert math.hypot(moved.x_m, moved.y_m) > 0.05 and moved.yaw_rad > 0.1
        old_world = scene.world
        assert scene.follow_clock(0.0).action == RESET
        assert scene.world is not old_world and old_world.client is None  # the old client is closed
        assert scene.world.time_s == 0.0
        odom = scene.base.odometry()
        assert abs(odom.x_m) < 0.01 and abs(odom.y_m) < 0.01 and abs(odom.yaw_rad) < 0.01
        assert scene.base.command == (0.0, 0.0), 'no command carried over from the old timeline'
        assert scene.arm.targets['joint1'] == 0.0
    finally:
        scene.close()


def test_a_clock_a_little_behind_leaves_the_scene_alone():
    scene = SimScene(scene_config())
    try:
        scene.follow_clock(3.0)
        scene.follow_clock(4.0)
        world = scene.world
        assert scene.follow_clock(3.9).action == HOLD
        assert scene.world is world and scene.world.time_s == pytest.approx(1.0)
    finally:
        scene.close()
