#!/usr/bin/env python3
"""The Robomaster report's user tracking: gimbal yaw/pitch speeds that keep the user centred.

Shoulder midpoint vs image centre (dead band ``epsilon``) -> geometry_msgs/Vector3 on
``gimbal/cmd_speed`` (z: yaw rad/s, positive left; y: pitch rad/s, positive up). Nobody
seen: sweep, reversing at ``yaw_min``/``yaw_max`` read against ``joint_states``
(``yaw_joint``). Stops (zero) when landmarks stop for ``timeout_s`` and on shutdown.
"""

import sys
import threading

import rospy
from geometry_msgs.msg import Vector3
from sensor_msgs.msg import JointState

from sk_tracking.control.rccar import UserTracker
from sk_tracking.core.params import MISSING, ParameterError, parse_float
from sk_tracking.msg import Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.params import private_lookup
from sk_tracking.rules.body import BodyRuleError


def get(name, default):
    value = private_lookup(name)
    return default if value is MISSING else value


def main():
    rospy.init_node('user_tracking')
    try:
        tracker = UserTracker(epsilon=parse_float(get('epsilon', 0.1), 'epsilon', 0.0, 0.49),
                              yaw_speed=parse_float(get('yaw_speed', 0.5), 'yaw_speed', 0.01, 5.0),
                              pitch_speed=parse_float(get('pitch_speed', 0.3), 'pitch_speed', 0.0, 5.0),
                              yaw_min=parse_float(get('yaw_min', -4.0), 'yaw_min'),
                              yaw_max=parse_float(get('yaw_max', 4.0), 'yaw_max'))
        timeout_s = parse_float(get('timeout_s', 1.0), 'timeout_s', 0.05)
        yaw_joint = str(get('yaw_joint', 'gimbal_yaw_joint'))
    except (ParameterError, BodyRuleError) as exc:
        rospy.logfatal(str(exc))
        sys.exit(2)
    lock = threading.Lock()
    reader = HolisticReader(('pose',))
    pub = rospy.Publisher('gimbal/cmd_speed', Vector3, queue_size=1)
    last = {'s': None}

    def send(yaw, pitch):
        pub.publish(Vector3(x=0.0, y=pitch, z=yaw))

    def on_joints(msg):
        if yaw_joint in msg.name and len(msg.position) == len(msg.name):
            with lock:
                tracker.set_yaw(msg.position[msg.name.index(yaw_joint)])

    def on_holistic(msg):
        read = reader.read_or_warn(msg, 'H_Topic')
        if read is None:
            return
        with lock:
            last['s'] = rospy.get_time()
            yaw, pitch = tracker.command(read[1].get('pose'))
        send(yaw, pitch)

    def on_timer(_event):
        with lock:
            stale = last['s'] is not None and rospy.get_time() - last['s'] > timeout_s
            if stale:
                last['s'] = None
        if stale:
            rospy.logwarn('no landmarks for %.1f s: gimbal stopped', timeout_s)
            send(0.0, 0.0)

    rospy.Subscriber('joint_states', JointState, on_joints, queue_size=10)
    rospy.Subscriber('H_Topic', Holistic, on_holistic, queue_size=1, buff_size=2 ** 20)
    timer = rospy.Timer(rospy.Duration(0.1), on_timer)

    def stop():
        timer.shutdown()
        send(0.0, 0.0)
        rospy.sleep(0.2)

    rospy.on_shutdown(stop)
    rospy.spin()


if __name__ == '__main__':
    main()
