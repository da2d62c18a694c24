#!/usr/bin/env python3
"""The Robomaster report's user tracking: gimbal yaw/pitch speeds that keep the user centred.

Shoulder midpoint vs image centre (dead band ``epsilon``) -> geometry_msgs/Vector3 on
``gimbal/cmd_speed`` (z: yaw rad/s, positive left; y: pitch rad/s, positive up). Nobody
seen in a frame: the report's sweep, reversing at ``yaw_min``/``yaw_max`` read against
``joint_states`` (``yaw_joint``) — only while frames arrive. The speeds go through the
safety layer (sk_tracking.control.guards.VelocityGuard on a wall-clock loop): bounded
by a gimbal's hard maximum, zero when landmarks stop for ``timeout_s``, after
``sync_timeout_s`` of wall time whatever /clock does, when /clock goes back, and on
shutdown.
"""

import threading

import rospy
from geometry_msgs.msg import Vector3
from sensor_msgs.msg import JointState

from sk_tracking.control.guards import VelocityGuard
from sk_tracking.control.safety import device_maximum
from sk_tracking.control.user_tracking_config import tracking_config
from sk_tracking.msg import Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.guard import GuardLoop, input_time, ros_clock, throttled_warn
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup


class UserTrackingNode:
    def __init__(self, config):
        self.tracker = config.tracker
        self.yaw_joint = config.yaw_joint
        self.lock = threading.Lock()
        self.reader = HolisticReader(('pose',))
        self.pub = rospy.Publisher('gimbal/cmd_speed', Vector3, queue_size=1)
        limit = device_maximum('gimbal', 'angular_radps')
        self.guard = VelocityGuard(self._send, (limit, limit), clock=ros_clock(), warn=throttled_warn(),
                                   input_name='landmarks', **config.timing)
        self.loop = GuardLoop(self.guard, name='user_tracking').start()
        rospy.Subscriber('joint_states', JointState, self._on_joints, queue_size=10)
        rospy.Subscriber('H_Topic', Holistic, self._on_holistic, queue_size=1, buff_size=2 ** 20)

    def _send(self, values):
        yaw, pitch = values
        self.pub.publish(Vector3(x=0.0, y=pitch, z=yaw))

    def _on_joints(self, msg):
        if self.yaw_joint in msg.name and len(msg.position) == len(msg.name):
            with self.lock:
                self.tracker.set_yaw(msg.position[msg.name.index(self.yaw_joint)])

    def _on_holistic(self, msg):
        read = self.reader.read_or_warn(msg, 'H_Topic')
        if read is None:
            return
        with self.lock:
            yaw, pitch = self.tracker.command(read[1].get('pose'))
        self.guard.command((yaw, pitch), 'user centred', input_time(msg.header.stamp))


def main():
    init_node('user_tracking')
    UserTrackingNode(build_or_exit(lambda: tracking_config(private_lookup)))
    rospy.spin()


if __name__ == '__main__':
    main()
