"""``/use_sim_time`` put back when the launch that set it ends (launch/sim_time.launch).

Two halves, on either side of roslaunch setting its parameters:

- :func:`previous_line` runs while roslaunch reads the launch file (``<param
  command="rosrun sk_tracking sim_time_restore.py --previous">``), before any parameter is
  set: it prints what the master holds now, as :func:`sk_tracking.core.param_restore.encode_saved`
  writes it (``unset`` when there is no master yet: roslaunch then starts a fresh one);
- :class:`SimTimeRestore`, a node of the launch, puts that value back on shutdown (the
  launch's normal end, as ``launch_end`` asks, or Ctrl-C; both reach it as SIGINT from
  roslaunch), unless the parameter holds something else by then
  (:func:`sk_tracking.core.param_restore.restore_action`).

It talks to the master with rosgraph's XML-RPC client, not rospy's parameter calls, so
it works in a shutdown hook and before any node exists. rospy is imported by the node's
half only: the launch-time half runs on every roslaunch that includes the file, and
importing rospy doubles its time on a busy machine.
"""

import socket
import xmlrpc.client

import rosgraph

from sk_tracking.core.param_restore import DELETE, KEEP, SET, Saved, encode_saved, restore_action

__all__ = ['PARAM', 'read_param', 'previous_line', 'SimTimeRestore']

PARAM = '/use_sim_time'
#: Longest wait for the master's answer (a master that does not answer is treated as none).
MASTER_TIMEOUT_S = 10.0


def read_param(master, name=PARAM):
    """:class:`Saved` of ``name`` on ``master`` (rosgraph.Master)."""
    if not master.hasParam(name):
        return Saved(False, None)
    return Saved(True, master.getParam(name))


def previous_line(caller_id='/sim_time_restore_previous'):
    """The line for the launch's ``previous`` parameter: what the master holds now."""
    old = socket.getdefaulttimeout()
    socket.setdefaulttimeout(MASTER_TIMEOUT_S)
    try:
        saved = read_param(rosgraph.Master(caller_id))
    except (OSError, xmlrpc.client.Error, rosgraph.MasterException):
        saved = Saved(False, None)  # no master yet: roslaunch starts one, holding nothing
    finally:
        socket.setdefaulttimeout(old)
    return encode_saved(saved.present, saved.value)


class SimTimeRestore:
    """Puts ``/use_sim_time`` back on this node's shutdown.

    Args:
        previous: :class:`Saved`, what the parameter held before the launch.
        value: what the launch set it to.
    """

    def __init__(self, previous, value):
        import rospy  # the node's half only (see the module's docstring)
        self._rospy = rospy
        self.previous, self.value = previous, value
        self.done = None
        rospy.on_shutdown(self.restore)

    def restore(self):
        """Applies :func:`restore_action` once; returns the action taken (None: no master)."""
        rospy = self._rospy
        if self.done is not None:
            return self.done
        master = rosgraph.Master(rospy.get_name())
        try:
            action, value = restore_action(self.previous, self.value, read_param(master))
            if action == DELETE:
                master.deleteParam(PARAM)
            elif action == SET:
                master.setParam(PARAM, value)
        except (OSError, xmlrpc.client.Error, rosgraph.MasterException) as err:
            rospy.logwarn('%s: could not put %s back: %s', rospy.get_name(), PARAM, err)
            return None
        self.done = action
        if action == KEEP:
            rospy.loginfo('%s: %s changed since the launch set it; left as it is', rospy.get_name(), PARAM)
        else:
            rospy.loginfo('%s: %s %s', rospy.get_name(), PARAM,
                          'deleted (it was not set)' if action == DELETE else 'put back to %r' % (value,))
        return action
