"""Two hosts: landmarks from one network namespace, detector and robot control on another.

The test makes two network namespaces joined by a veth pair (10.213.x.1 and .2), runs
the ROS master and the landmark replay (the publisher's stand-in) on host A, the
detector, robot control and a cmd_vel probe on host B, and a second cmd_vel probe on A,
each with ``ROS_MASTER_URI`` pointing at A and ``ROS_IP`` set to its own host. Landmarks
cross A -> B, commands B -> A. Then the link goes down: robot control on B must publish
zero within its timeout. Namespaces are removed in teardown, whatever happened.
Needs root (ip netns); skipped with the reason otherwise.
"""

import os
import re
import subprocess
import sys
import time

import pytest

HERE = os.path.dirname(os.path.realpath(__file__))
sys.path.insert(0, HERE)
from cmd_vel_probe import STOP_BOUND_S  # noqa: E402
from faults_replay_node import Node, detector_args, train_bundle, wait_until  # noqa: E402

TIMEOUT_S = 0.5
MARGIN_S = STOP_BOUND_S  # generous, for a busy machine: the test proves the stop, not its speed
DEADLINE_S = 30.0
PORT = 11000 + os.getpid() % 1000


pytestmark = pytest.mark.system  # starts programs (ROS, Xvfb, commands): make test only, not make test-fast


def ip(*args, check=True):
    return subprocess.run(['ip'] + list(args), capture_output=True, text=True, check=check)


def cmd_lines(node):
    """[(monotonic s, linear.x)] from a probe's output."""
    return [(float(t), float(x)) for t, x in re.findall(r'^CMD (\S+) (\S+) \S+$', node.output(), re.M)]


@pytest.fixture
def hosts(tmp_path):
    tag = str(os.getpid() % 100000)
    ns_a, ns_b, dev_a, dev_b = 'skA' + tag, 'skB' + tag, 'vskA' + tag, 'vskB' + tag
    subnet = '10.213.%d' % (os.getpid() % 250 + 1)
    out = ip('netns', 'add', ns_a, check=False)
    if out.returncode != 0:
        pytest.skip('cannot make network namespaces here (%s): needs root and iproute2' % out.stderr.strip())
    made = [ns_a]
    nodes = []
    try:
        ip('netns', 'add', ns_b)
        made.append(ns_b)
        ip('link', 'add', dev_a, 'type', 'veth', 'peer', 'name', dev_b)
        ip('link', 'set', dev_a, 'netns', ns_a)
        ip('link', 'set', dev_b, 'netns', ns_b)
        for ns, dev, addr in ((ns_a, dev_a, subnet + '.1'), (ns_b, dev_b, subnet + '.2')):
            ip('-n', ns, 'addr', 'add', addr + '/24', 'dev', dev)
            ip('-n', ns, 'link', 'set', dev, 'up')
            ip('-n', ns, 'link', 'set', 'lo', 'up')
        master = 'http://%s.1:%d' % (subnet, PORT)
        ros_home = str(tmp_path / 'ros_home')

        def env(host):
            return {'ROS_MASTER_URI': master, 'ROS_IP': '%s.%d' % (subnet, host), 'ROS_HOSTNAME': '',
                    'ROS_HOME': ros_home}

        yield {'ns': (ns_a, ns_b), 'dev_a': dev_a, 'env_a': env(1), 'env_b': env(2), 'nodes': nodes,
               'dir': str(tmp_path)}
    finally:
        for node in reversed(nodes):
            if node.alive():
                node.kill()
        for ns in made:
            ip('netns', 'pids', ns, check=False)
            pids = ip('netns', 'pids', ns, check=False).stdout.split()
            for pid in pids:
                subprocess.run(['kill', '-9', pid], check=False)
            ip('netns', 'del', ns, check=False)


def test_landmarks_and_commands_cross_hosts_and_a_cut_link_stops_the_robot(hosts):
    ns_a, ns_b = hosts['ns']
    d = hosts['dir']
    actions = train_bundle(d)
    env_a = dict(hosts['env_a'])
    env_a.pop('ROS_HOSTNAME')
    env_b = dict(hosts['env_b'])
    env_b.pop('ROS_HOSTNAME')
    on_a = ['ip', 'netns', 'exec', ns_a]
    on_b = ['ip', 'netns', 'exec', ns_b]
    roscore = subprocess.Popen(on_a + ['env'] + ['%s=%s' % kv for kv in env_a.items()]
                               + ['roscore', '-p', str(PORT)],
                               stdout=open(os.path.join(d, 'roscore.log'), 'w'), stderr=subprocess.STDOUT)

    class Core:
        def alive(self):
            return roscore.poll() is None

        def kill(self):
            roscore.kill()
            roscore.wait(10)
    hosts['nodes'].append(Core())
    probe = os.path.join(HERE, 'faults_probe_node.py')
    replay = os.path.join(HERE, 'faults_replay_node.py')
    specs = [
        (on_b, env_b, Node('robot_control.py', 'robot_control', ['_timeout_s:=%g' % TIMEOUT_S,
                                                                  '_cmd_vel_topics:=cmd_vel'], d)),
        (on_b, env_b, Node('detector.py', 'detector', detector_args(d, actions), d)),
        (on_b, env_b, Node(probe, 'probe_b', [], d)),
        (on_a, env_a, Node(probe, 'probe_a', [], d)),
        (on_a, env_a, Node(replay, 'replay', ['_rate_hz:=30'], d)),
    ]
    # rospy nodes wait for the master by themselves; start them once it answers.
    master_up = wait_until(lambda: subprocess.run(
        on_a + ['env'] + ['%s=%s' % kv for kv in env_a.items()] + ['rosnode', 'list'],
        capture_output=True).returncode == 0, 30.0, 0.5)
    assert master_up, open(os.path.join(d, 'roscore.log')).read()
    nodes = {}
    for prefix, env, node in specs:
        node.prefix, node.env = prefix, dict(os.environ, **env)
        hosts['nodes'].append(node.start())
        nodes[node.name] = node

    def driving(probe_name, after=0.0):
        return [t for t, x in cmd_lines(nodes[probe_name]) if t > after and x > 0]

    assert wait_until(lambda: driving('probe_b') and driving('probe_a'), 60.0, 0.1), \
        {n: node.output()[-1500:] for n, node in nodes.items()}

    t_cut = time.monotonic()
    ip('-n', ns_a, 'link', 'set', hosts['dev_a'], 'down')
    zero = wait_until(lambda: [t for t, x in cmd_lines(nodes['probe_b']) if t > t_cut and x == 0.0],
                      DEADLINE_S, 0.02)
    assert zero, 'robot control on host B did not stop after the link was cut:\n%s' % nodes['robot_control'].output()
    latency = zero[0] - t_cut
    print('two hosts: zero Twist %.3f s after the link was cut' % latency)
    assert latency < TIMEOUT_S + MARGIN_S
    time.sleep(2.0)  # then it stays stopped (a bounded wait): no landmark can arrive any more
    assert driving('probe_b', zero[0]) == []
    assert all(node.alive() for node in nodes.values())
