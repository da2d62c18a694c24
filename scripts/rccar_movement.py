#!/usr/bin/env python3
"""The Robomaster report's movement node: ``/cmd_command`` averaged every ``period_s`` -> Twist on ``rccar/cmd_vel``.

linear.x = mean movement * velocity_speed, angular.z = mean direction * direction_speed
(positive turns left, REP 103). An empty window sends zero; so does shutdown. The
Twist topic is the car's own (``rccar/cmd_vel``), not the global ``cmd_vel`` another
demo may drive: remap it to the base's topic.
"""

import sys
import threading

import rospy
from geometry_msgs.msg import Twist
from std_msgs.msg import String

from sk_tracking.control.rccar import CommandAverager, CommandError, parse_command
from sk_tracking.core.params import ParameterError, Params
from sk_tracking.ros.params import private_lookup
from sk_tracking.rules.body import BodyRuleError

CMD_VEL_TOPIC = 'rccar/cmd_vel'


#: This node's private parameters (typed reads that name the parameter on a bad value).
PARAMS = Params(private_lookup)


def main():
    rospy.init_node('rccar_movement')
    try:
        averager = CommandAverager(PARAMS.number('velocity_speed', 0.3, 0.0, 2.0), PARAMS.number('direction_speed', 0.8, 0.0, 4.0))
        period_s = PARAMS.number('period_s', 0.5, 0.05)
        topic = PARAMS.text('command_topic', '/cmd_command')
    except (ParameterError, BodyRuleError) as exc:
        rospy.logfatal(str(exc))
        sys.exit(2)
    lock = threading.Lock()
    pub = rospy.Publisher(CMD_VEL_TOPIC, Twist, queue_size=1)

    def on_command(msg):
        try:
            d, m = parse_command(msg.data)
        except CommandError as exc:
            rospy.logwarn_throttle(5.0, 'dropping %s: %s' % (topic, exc))
            return
        with lock:
            averager.add(d, m)

    def on_timer(_event):
        with lock:
            speed, turn = averager.flush()
        twist = Twist()
        twist.linear.x, twist.angular.z = speed, turn
        pub.publish(twist)

    rospy.Subscriber(topic, String, on_command, queue_size=50)
    timer = rospy.Timer(rospy.Duration(period_s), on_timer)

    def stop():
        timer.shutdown()
        pub.publish(Twist())
        rospy.sleep(0.2)

    rospy.on_shutdown(stop)
    rospy.spin()


if __name__ == '__main__':
    main()
