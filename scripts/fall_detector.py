#!/usr/bin/env python3
"""Fall detection (the manual's 9.5): sk_tracking/Alarm on ``alarm`` and the sway on ``fall/cmd_vel``.

While the person is fallen the alarm sounds (active, the manual's 1000 Hz pattern) and
the robot sways forward and back at ``sway_speed_mps``; when they are up again one
clear beep (inactive alarm with the 1900 Hz pattern) and a zero Twist. The sway goes
through the safety layer (sk_tracking.control.guards.VelocityGuard, ticked on the wall
clock by sk_tracking.ros.guard.GuardLoop): it stops when landmarks stop arriving for
``timeout_s`` (ROS time), after ``sync_timeout_s`` of wall time whatever /clock does, when
/clock goes back, and on shutdown; ``sway_speed_mps`` is bounded by a base's hard maximum.

``alarm`` is latched and starts with an inactive, silent Alarm (frequency 0), so a
late subscriber (``rostopic echo -n1 alarm``) learns the state at once. The sway's
topic is the node's own (``fall/cmd_vel``), not the global ``cmd_vel``: two demos
started together do not fight over one base; remap it, or feed it to cmd_vel_mux.
"""

import threading

import rospy
from geometry_msgs.msg import Twist

from sk_tracking.control.fall_config import fall_config
from sk_tracking.control.guards import VelocityGuard
from sk_tracking.msg import Alarm, Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.guard import GuardLoop, input_time, ros_clock, throttled_warn
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.rules.fall import CLEAR_BEEP, FALL_ALARM

CMD_VEL_TOPIC = 'fall/cmd_vel'
SILENT = (0.0, 0.0, 0.0, 0)  # no tone: the state before the first fall


def alarm_msg(pattern, active):
    msg = Alarm()
    msg.header.stamp = rospy.Time.now()
    msg.active = active
    msg.frequency_hz, msg.on_time_s, msg.off_time_s, msg.repeat = pattern
    return msg


class FallDetectorNode:
    def __init__(self, config):
        self.detector = config.detector
        self.sway = config.sway
        self.reader = HolisticReader(('pose',))
        self.lock = threading.Lock()
        self.fallen = False
        self.alarm_pub = rospy.Publisher('alarm', Alarm, queue_size=10, latch=True)
        self.cmd_pub = rospy.Publisher(CMD_VEL_TOPIC, Twist, queue_size=1)
        self.clock = ros_clock()
        self.guard = VelocityGuard(self._send, (self.sway.speed_mps,), clock=self.clock, warn=throttled_warn(),
                                   input_name='landmarks', **config.timing)
        self.alarm_pub.publish(alarm_msg(SILENT, False))
        self.loop = GuardLoop(self.guard, tick=self._tick, name='fall_sway').start()
        rospy.Subscriber('H_Topic', Holistic, self._on_holistic, queue_size=1, buff_size=2 ** 20)

    def _send(self, values):
        twist = Twist()
        twist.linear.x = values[0]
        self.cmd_pub.publish(twist)

    def _on_holistic(self, msg):
        read = self.reader.read_or_warn(msg, 'H_Topic')
        if read is None or msg.width == 0 or msg.height == 0:
            return
        with self.lock:
            was = self.fallen
            self.fallen = self.detector.update(read[1].get('pose'), msg.width, msg.height)
            changed = was != self.fallen
        self.guard.feed(input_time(msg.header.stamp))
        if changed:
            rospy.loginfo('person %s', 'fallen: alarm' if self.fallen else 'up again')
            self.alarm_pub.publish(alarm_msg(FALL_ALARM if self.fallen else CLEAR_BEEP, self.fallen))
        self._tick()

    def _tick(self):
        """The sway's speed now (zero unless fallen); the guard decides what goes out."""
        now = self.clock()
        with self.lock:
            active = self.fallen and self.guard.fresh(now)
            speed = self.sway.linear_x(now, active)
        self.guard.set_target((speed,), 'up again' if not self.fallen else 'no landmarks', now)
        self.guard.tick(now)


def main():
    init_node('fall_detector')
    config = build_or_exit(lambda: fall_config(private_lookup))
    FallDetectorNode(config)
    rospy.spin()


if __name__ == '__main__':
    main()
