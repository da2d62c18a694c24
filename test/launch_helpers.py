"""A master of the test's own and roslaunch processes on it, as a user runs them from two
terminals (test_launch_pairs.py, test_sim_time_restore.py).

- :class:`Master`: ``roscore`` on a free port; ``env`` for the processes that use it, and
  what they need to look at on it (parameters, nodes) through rosgraph's XML-RPC client,
  without a node of the test's own;
- :class:`Launch`: one ``roslaunch`` in a session of its own, its output in a log file;
  ``processes()`` asks its XML-RPC server which of its processes run and which have ended
  (a node killed because another registered with its name ends there too), ``stop()``
  ends it as Ctrl-C does.

Every wait polls a state with a deadline (``ros_helpers.wait_for``), never a fixed sleep.
"""

import os
import signal
import subprocess
import xmlrpc.client

import rosgraph

from ros_helpers import wait_for
from rviz_view import free_port, start_launch, stop, tail

#: roscore's or roslaunch's start on a 2-core machine running other work beside the tests.
START_DEADLINE_S = 120.0
#: What roslaunch prints for a node that lost its name to a newer node.
DUPLICATE_NAME = 'new node registered with same name'


class Master:
    """``roscore`` on a free port, for the ``with`` block."""

    def __init__(self, log_dir):
        self.port = free_port()
        self.uri = 'http://localhost:%d' % self.port
        self.env = dict(os.environ, ROS_MASTER_URI=self.uri, ROS_HOME=str(log_dir))
        self.env.pop('ROS_NAMESPACE', None)
        self.log = os.path.join(str(log_dir), 'roscore.log')
        self.proc = None

    def __enter__(self):
        self.proc = start_launch(['roscore', '-p', str(self.port)], self.env, self.log)
        try:
            wait_for(self._up, timeout_s=START_DEADLINE_S, what='roscore on port %d' % self.port)
        except AssertionError:
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc):
        if self.proc is not None:
            stop(self.proc)
        return False

    def api(self):
        return rosgraph.Master('/launch_test', master_uri=self.uri)

    def _up(self):
        try:
            return self.api().hasParam('/rosdistro')
        except OSError:
            return False

    def has_param(self, name):
        return self.api().hasParam(name)

    def get_param(self, name):
        return self.api().getParam(name)

    def set_param(self, name, value):
        self.api().setParam(name, value)

    def delete_param(self, name):
        if self.api().hasParam(name):
            self.api().deleteParam(name)

    def nodes(self):
        """Every node name the master knows (publishers, subscribers and service providers)."""
        state = self.api().getSystemState()
        return {node for kind in state for _topic, nodes in kind for node in nodes}

    def pid_of(self, node):
        """The pid of the process the master knows as ``node`` (it answers getPid), or None.

        A node that registers a name another node holds takes it over: the master then
        names the newer process, so a changed pid tells a clash without waiting for the
        older one to die.
        """
        try:
            uri = self.api().lookupNode(node)
            code, _msg, pid = xmlrpc.client.ServerProxy(uri).getPid('/launch_test')
            return pid if code == 1 else None
        except (OSError, xmlrpc.client.Error, rosgraph.MasterException):
            return None

    def alive(self, node):
        """True when ``node`` is registered and answers its own XML-RPC API (getPid)."""
        return self.pid_of(node) is not None


class Launch:
    """One ``roslaunch`` on ``master``: ``Launch(master, log_path, 'sk_tracking', 'sim.launch', 'arm:=false')``.

    ``env``: its environment (default ``master.env``; a display's for RViz).
    """

    def __init__(self, master, log_path, *args, env=None):
        self.master = master
        self.args = args
        self.log_path = str(log_path)
        self.proc = start_launch(['roslaunch', '--wait'] + list(args), env or master.env, self.log_path)
        self._server = None

    def __repr__(self):
        return 'roslaunch %s' % ' '.join(self.args)

    def output(self):
        with open(self.log_path, errors='replace') as f:
            return f.read()

    def tail(self, n=3000):
        return tail(self.log_path, n)

    def server(self):
        """This roslaunch's XML-RPC server (found among /roslaunch/uris by its pid), or None."""
        if self._server is None:
            try:
                uris = self.master.get_param('/roslaunch/uris')
            except (OSError, rosgraph.MasterException):
                return None
            for uri in uris.values():
                proxy = xmlrpc.client.ServerProxy(uri)
                try:
                    code, _msg, pid = proxy.get_pid()
                except (OSError, xmlrpc.client.Error):
                    continue
                if code == 1 and pid == self.proc.pid:
                    self._server = proxy
        return self._server

    def processes(self):
        """``(running, ended)``: the names roslaunch gives its processes (``NAME-N``) in each state."""
        server = self.server()
        if server is None:
            return set(), set()
        try:
            code, _msg, (active, dead) = server.list_processes()
        except (OSError, xmlrpc.client.Error):
            return set(), set()
        if code != 1:
            return set(), set()
        return {name for name, _count in active}, {name for name, _count in dead}

    def wait_running(self, nodes, timeout_s=START_DEADLINE_S):
        """Waits until every node name of ``nodes`` is registered and answers; returns the nodes."""
        def missing():
            if self.proc.poll() is not None:
                raise AssertionError('%r ended (exit %s) before its nodes were up:\n%s'
                                     % (self, self.proc.returncode, self.tail()))
            return sorted(n for n in nodes if not self.master.alive(n))
        wait_for(missing, lambda m: not m, timeout_s=timeout_s, what='the nodes of %r' % (self,))
        return nodes

    def wait_end(self, timeout_s=START_DEADLINE_S):
        """Waits for roslaunch to end by itself; returns its exit code."""
        wait_for(lambda: self.proc.poll() is not None, timeout_s=timeout_s, what='%r to end by itself' % (self,))
        return self.proc.returncode

    def stop(self):
        """Ends it as Ctrl-C does; returns its exit code."""
        return stop(self.proc, timeout_s=START_DEADLINE_S)

    def kill(self):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()


def launch_nodes(*args, env=None):
    """The node names ``roslaunch --nodes`` lists for a launch (no master needed)."""
    out = subprocess.run(['roslaunch', '--nodes'] + list(args), capture_output=True, text=True, timeout=120,
                         env=env)
    assert out.returncode == 0, out.stderr
    return set(out.stdout.split())

