"""The Robomaster report's user-tracking gimbal: it centres the user and sweeps between its yaw limits."""

from body_synthetic import figure

from sk_tracking.control.user_tracker import UserTracker


def test_tracker_centres_the_user():
    t = UserTracker(epsilon=0.1, yaw_speed=0.5, pitch_speed=0.3)
    assert t.command(figure()) == (0.0, 0.3)  # centred sideways, shoulders above centre
    assert t.command(figure(shift=(200, 100)))[0] == -0.5  # user to the right: turn right
    assert t.command(figure(shift=(-200, 100)))[0] == 0.5


def test_sweep_reverses_at_yaw_limits():
    t = UserTracker(yaw_speed=0.5, yaw_min=-1.0, yaw_max=1.0)
    yaw, speeds = 0.0, []
    for _ in range(100):
        t.set_yaw(yaw)
        speed, pitch = t.command(None)
        assert pitch == 0.0
        speeds.append(speed)
        yaw += speed * 0.1
    # Starts turning right (negative), reverses at -1, reverses again at +1.
    assert speeds[0] < 0
    flips = [i for i in range(1, len(speeds)) if speeds[i] != speeds[i - 1]]
    assert len(flips) >= 2
    t.set_yaw(-1.2)
    assert t.sweep() > 0
    t.set_yaw(1.2)
    assert t.sweep() < 0
