#!/usr/bin/env python3
"""The Robomaster report's gesture node: wrists vs shoulders -> "direction,movement" on ``/cmd_command``.

Left arm (the person's own) sets the direction, right arm the movement: Out+Up 1,
Out+Down -1, In or level 0. Nothing is published when shoulders or wrists are not
visible enough, so the movement node's window empties and the robot stops.
"""

import rospy
from std_msgs.msg import String

from sk_tracking.control.rccar import WristStates, rc_command
from sk_tracking.core.params import Params
from sk_tracking.msg import Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup


#: This node's private parameters (typed reads that name the parameter on a bad value).
PARAMS = Params(private_lookup)


def main():
    init_node('rccar_command')
    states = build_or_exit(lambda: WristStates(out_threshold=PARAMS.number('out_threshold', 1.0, 0.0),
                                               vertical_threshold=PARAMS.number('vertical_threshold', 0.25, 0.0),
                                               min_visibility=PARAMS.number('min_visibility', 0.5, 0.0, 1.0)))
    topic = build_or_exit(lambda: PARAMS.topic('command_topic', '/cmd_command'))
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
