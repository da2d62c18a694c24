#!/usr/bin/env python3
"""The Robomaster report's gesture node: wrists vs shoulders -> "direction,movement" on ``/cmd_command``.

Left arm (the person's own) sets the direction, right arm the movement: Out+Up 1,
Out+Down -1, In or level 0. Nothing is published when shoulders or wrists are not
visible enough, so the movement node's window empties and the robot stops.
"""

import rospy
from std_msgs.msg import String

from sk_tracking.control.rccar import rc_command
from sk_tracking.control.rccar_config import rccar_command_config
from sk_tracking.msg import Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup


def main():
    init_node('rccar_command')
    config = build_or_exit(lambda: rccar_command_config(private_lookup))
    states, topic = config.states, config.topic
    reader = HolisticReader(('pose',))
    pub = rospy.Publisher(topic, String, queue_size=10)

    def on_holistic(msg):
        read = reader.read_or_warn(msg, 'H_Topic')
        if read is None or msg.width == 0 or msg.height == 0:
            return
        command = rc_command(states.states(read[1].get('pose'), msg.width, msg.height))
        if command:
            pub.publish(String(data=command))
        else:
            rospy.logdebug_throttle(2.0, 'not full body visibility: no command')

    rospy.Subscriber('H_Topic', Holistic, on_holistic, queue_size=1, buff_size=2 ** 20)
    rospy.spin()


if __name__ == '__main__':
    main()
