"""The Robomaster rc car: wrist states, the 9-command table, the 0.5 s averaging window
(the user-tracking gimbal: test_user_tracker.py)."""

import pytest
from body_synthetic import H, W, figure

from sk_tracking.control.rccar import (COMMAND_TABLE, CommandAverager, RcCommandFormatError, WristStates,
                                       parse_command, rc_command)
from sk_tracking.perception.landmarks import Pose

STATES = WristStates()
# Shoulders at x 360 (left) and 280 (right), y 140: shoulder width 80 px.
LEFT = {'up': (500, 40), 'down': (500, 240), 'in': (370, 300)}
RIGHT = {'up': (140, 40), 'down': (140, 240), 'in': (270, 300)}
VALUE = {'up': 1, 'down': -1, 'in': 0}


@pytest.mark.parametrize('left', ['up', 'in', 'down'])
@pytest.mark.parametrize('right', ['up', 'in', 'down'])
def test_nine_commands(left, right):
    command = rc_command(STATES.states(figure(LEFT[left], RIGHT[right]), W, H))
    assert command == '%d,%d' % (VALUE[left], VALUE[right])
    assert command in COMMAND_TABLE


def test_table_meanings():
    assert len(COMMAND_TABLE) == 9
    assert COMMAND_TABLE['1,1'] == ('left', 'F')
    assert COMMAND_TABLE['-1,-1'] == ('right', 'B')
    assert COMMAND_TABLE['0,0'] == ('STOP', 'STOP')


def test_level_arm_out_is_stop():
    assert rc_command(STATES.states(figure((520, 140), (120, 140)), W, H)) == '0,0'


def test_low_visibility_gives_no_command():
    pose = figure(LEFT['up'], RIGHT['up'])
    pose[Pose.RIGHT_WRIST, 3] = 0.2
    assert rc_command(STATES.states(pose, W, H)) == ''
    assert rc_command(WristStates(min_visibility=0.1).states(pose, W, H)) == '1,1'
    assert rc_command(STATES.states(None, W, H)) == ''


def test_parse_command():
    assert parse_command('-1,1') == (-1, 1)
    for bad in ('1', '2,0', 'a,b', '1,0,1'):
        with pytest.raises(RcCommandFormatError):
            parse_command(bad)


def test_window_average_is_scaled():
    avg = CommandAverager(velocity_speed=0.5, direction_speed=1.0)
    for d, m in [(1, 1), (1, 1), (0, 1), (-1, -1)]:
        avg.add(d, m)
    speed, turn = avg.flush()
    assert speed == pytest.approx(0.5 * 0.5) and turn == pytest.approx(0.25 * 1.0)


def test_empty_window_is_zero_and_window_is_cleared():
    avg = CommandAverager(0.5, 1.0)
    assert avg.flush() == (0.0, 0.0)
    avg.add(1, 1)
    assert avg.flush() == (0.5, 1.0)
    assert avg.flush() == (0.0, 0.0)  # nothing new in the next window: stop
