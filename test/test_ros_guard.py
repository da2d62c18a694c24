"""The safety layer's ROS glue (sk_tracking.ros.guard): an input's time on the mover's clock.

rospy's parameter server and clock are replaced by stand-ins (the logic under test is
which time counts, not ROS); the nodes' behaviour is mover_stops.test's.
"""

import pytest
import rospy

from sk_tracking.ros import guard


@pytest.fixture
def ros_time(monkeypatch):
    state = {'sim': True, 'now': 1000.0}
    monkeypatch.setattr(rospy, 'get_param', lambda name, default=None: state['sim'] if name == '/use_sim_time'
                        else default)
    monkeypatch.setattr(rospy, 'get_time', lambda: state['now'])
    return state


def test_in_sim_time_an_input_counts_at_its_stamp(ros_time):
    assert guard.input_time(rospy.Time.from_sec(999.9)) == pytest.approx(999.9)


def test_a_stamp_an_hour_ahead_counts_as_now(ros_time):
    assert guard.input_time(rospy.Time.from_sec(1000.0 + 3600.0)) == 1000.0


def test_an_input_without_a_stamp_counts_as_now(ros_time):
    assert guard.input_time(rospy.Time(0)) == 1000.0


def test_in_wall_clock_time_an_input_counts_at_the_monotonic_clock(ros_time, monkeypatch):
    ros_time['sim'] = False
    monkeypatch.setattr(guard.time, 'monotonic', lambda: 42.0)
    assert guard.input_time(rospy.Time.from_sec(1e9)) == 42.0
    assert guard.ros_clock() is guard.time.monotonic
