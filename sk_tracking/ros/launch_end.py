"""Ending a launch as Ctrl-C would, when the node's work is done.

roslaunch reports the exit of a ``required="true"`` node in a red "REQUIRED process has
died!" banner even when it finished its job and exited with 0. Launch files whose end is
the normal outcome (record.launch, train.launch) instead mark no node required: the node
whose job decides the end asks the roslaunch that started it to shut down, through the
same SIGINT a user's Ctrl-C sends. Every node then gets its normal shutdown (the listener
writes out every row, rosbag closes the bag) and roslaunch exits 0.

The roslaunch is found through its XML-RPC server (``/roslaunch/uris/*`` on the
parameter server, ``get_pid``) and must be this process's parent, so a node run with
rosrun, in rostest or by another launch never signals anything.
"""

import os
import signal
import xmlrpc.client

import rospy

__all__ = ['LaunchParent', 'EndAfterProcess', 'end_launch']


class LaunchParent:
    """The roslaunch that started this node, or nothing (``found`` false)."""

    def __init__(self):
        self.pid, self.proxy = None, None
        try:
            uris = rospy.get_param('/roslaunch/uris', {})
        except (KeyError, OSError, rospy.ROSException):
            uris = {}
        parent = os.getppid()
        for uri in uris.values() if isinstance(uris, dict) else ():
            proxy = xmlrpc.client.ServerProxy(uri)
            try:
                code, _msg, pid = proxy.get_pid()
            except (OSError, xmlrpc.client.Error):
                continue  # a roslaunch that has gone: its parameter outlives it
            if code == 1 and pid == parent:
                self.pid, self.proxy = pid, proxy
                break

    @property
    def found(self):
        return self.pid is not None

    def has_ended(self, node_name):
        """True when the launch lists the process of ``node_name`` (base name) as dead."""
        try:
            code, _msg, (_active, dead) = self.proxy.list_processes()
        except (OSError, xmlrpc.client.Error):
            return False
        # roslaunch names a node's process NAME-N.
        return code == 1 and any(name.rsplit('-', 1)[0] == node_name for name, _count in dead)

    def shutdown(self, reason):
        rospy.loginfo('%s: ending the launch', reason)
        os.kill(self.pid, signal.SIGINT)


def end_launch(reason):
    """Ends the parent roslaunch (if there is one); returns whether one was asked."""
    parent = LaunchParent()
    if parent.found:
        parent.shutdown(reason)
    return parent.found


class EndAfterProcess:
    """Ends the parent roslaunch once the launch's process of another node has exited.

    Args:
        node_name: base name of the node (``mediapipe``), as in its ``<node name=...>``.
        period_s: polling period in seconds.

    Under no roslaunch (rosrun, rostest) it does nothing.
    """

    def __init__(self, node_name, period_s=0.5):
        self.node_name = node_name
        self.parent = LaunchParent()
        self.done = False
        self.timer = rospy.Timer(rospy.Duration(period_s), self._poll) if self.parent.found else None
        if self.timer is None:
            rospy.logdebug('no parent roslaunch: %s ending does not end anything', node_name)

    def _poll(self, _event):
        if self.done or not self.parent.has_ended(self.node_name):
            return
        self.done = True
        self.timer.shutdown()
        self.parent.shutdown('%s has finished' % self.node_name)
