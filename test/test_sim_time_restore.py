"""A launch that sets /use_sim_time puts it back when it ends (issue #24 item 4).

On a master of the test's own that outlives the launches (as a user's roscore does), a
demo-like launch (test/sim_time_demo.launch: sim.launch in simulated time and the demo's
monitor, which ends the launch as demo.launch's end does) runs to its end, or is ended
with Ctrl-C; then /use_sim_time holds what it held before (deleted when it was unset),
and ``rostopic echo -n 3`` of a wall-clock topic gets its messages: the topic of a node
paced by rospy.Rate (test/rate_ticker_node.py), which under a stale /use_sim_time sends
one and then waits for a /clock that never comes.
"""

import os
import subprocess
import sys

import pytest

from launch_helpers import Launch, Master, START_DEADLINE_S
from ros_helpers import wait_for

#: roscore, roslaunch, rostopic processes.
pytestmark = pytest.mark.system

PARAM = '/use_sim_time'
HERE = os.path.dirname(os.path.abspath(__file__))
#: rospy's start and three messages at 5 Hz on a busy 2-core machine.
ECHO_DEADLINE_S = 90


@pytest.fixture(scope='module')
def master(tmp_path_factory):
    with Master(tmp_path_factory.mktemp('ros_home')) as m:
        yield m


@pytest.fixture
def unset(master):
    master.delete_param(PARAM)


def sim_time_state(master):
    return (True, master.get_param(PARAM)) if master.has_param(PARAM) else (False, None)


def ticks_echoed(master):
    """A node paced by rospy.Rate (test/rate_ticker_node.py), started now, and
    ``rostopic echo -n 3`` of its topic: True when the three arrive within the deadline.
    Under a stale /use_sim_time the node waits for a /clock after its first message."""
    ticker = subprocess.Popen([sys.executable, os.path.join(HERE, 'rate_ticker_node.py')], env=master.env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        out = subprocess.run(['rostopic', 'echo', '-n', '3', '/wall_tick'], env=master.env, capture_output=True,
                             text=True, timeout=ECHO_DEADLINE_S, stdin=subprocess.DEVNULL)
        return out.stdout.count('data: "tick"') == 3
    except subprocess.TimeoutExpired:
        return False
    finally:
        ticker.terminate()
        ticker.wait(30)


def run_demo_like(master, tmp_path, *args):
    return Launch(master, tmp_path / 'roslaunch.log', os.path.join(HERE, 'sim_time_demo.launch'),
                  'out_dir:=%s' % (tmp_path / 'out'), *args)


def restore_node_running(launch):
    return any(name.startswith('sim_time_restore') for name in launch.processes()[0])


def test_a_run_to_its_end_leaves_use_sim_time_unset_and_echo_works(master, unset, tmp_path):
    launch = run_demo_like(master, tmp_path)
    try:
        # while it runs, the launch's nodes follow /clock
        wait_for(lambda: sim_time_state(master), lambda s: s == (True, True), timeout_s=START_DEADLINE_S,
                 what='/use_sim_time true while the launch runs')
        code = launch.wait_end()
    finally:
        launch.kill()
    assert code == 0, launch.tail()
    assert 'demo run over' in launch.output(), 'the monitor did not end the launch:\n' + launch.tail()
    # (what /use_sim_time holds, whether a rate-paced node's topic could be echoed)
    assert (sim_time_state(master), ticks_echoed(master)) == ((False, None), True), launch.tail()


def test_ctrl_c_puts_back_the_old_value(master, tmp_path):
    master.set_param(PARAM, False)
    launch = run_demo_like(master, tmp_path, 'max_duration_s:=600')
    try:
        launch.wait_running(['/simulator', '/demo_monitor'])
        wait_for(lambda: restore_node_running(launch), timeout_s=START_DEADLINE_S, what='the restoring node')
        assert sim_time_state(master) == (True, True)
        code = launch.stop()
    finally:
        launch.kill()
    assert code == 0, launch.tail()
    assert (sim_time_state(master), ticks_echoed(master)) == ((True, False), True), launch.tail()


def test_a_launch_that_sets_it_false_puts_back_true(master, tmp_path):
    """sim.launch's default sets /use_sim_time false; a true before it (a bag played with --clock) comes back."""
    master.set_param(PARAM, True)
    launch = run_demo_like(master, tmp_path, 'use_sim_time:=false')
    try:
        wait_for(lambda: sim_time_state(master), lambda s: s == (True, False), timeout_s=START_DEADLINE_S,
                 what='/use_sim_time false while the launch runs')
        assert launch.wait_end() == 0, launch.tail()
    finally:
        launch.kill()
    assert sim_time_state(master) == (True, True), launch.tail()
