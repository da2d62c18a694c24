"""The simulated drone: takeoff, moves and flips only in flight, clamped speeds, a stop without commands."""

import pytest

from sk_tracking.control.drone_commands import DroneConfigError
from sk_tracking.sim.drone import FLYING, LANDED, SimulatedDrone


def test_simulated_drone_takeoff_move_flip_land():
    drone = SimulatedDrone(takeoff_height_m=1.2)
    drone.command_velocity((0.5, 0, 0), (0, 0, 0))
    drone.step(1.0)
    assert drone.state == LANDED and drone.position == [0.0, 0.0, 0.0]  # no motion on the ground
    drone.flip('l')
    assert drone.flips == []
    drone.takeoff()
    assert drone.state == FLYING and drone.position[2] == pytest.approx(1.2)
    for _ in range(10):
        drone.command_velocity((0.5, 0, 0), (0, 0, 0))
        drone.step(0.1)
    assert drone.position[0] == pytest.approx(0.5)
    drone.flip('b')
    drone.land()
    assert drone.state == LANDED and drone.position[2] == 0.0
    assert drone.events == ['takeoff', 'flip b', 'land']


def test_simulated_drone_clamps_and_stops_without_commands():
    drone = SimulatedDrone(max_linear_mps=0.4, cmd_timeout_s=0.5)
    drone.takeoff()
    drone.command_velocity((3.0, 0, 0), (0, 0, 0))
    assert drone.velocity[0][0] == 0.4
    for _ in range(20):
        drone.step(0.1)
    assert not drone.moving
    assert drone.position[0] == pytest.approx(0.4 * 0.5, abs=0.05)
    with pytest.raises(DroneConfigError):
        drone.flip('u')
