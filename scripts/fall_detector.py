#!/usr/bin/env python3
"""Fall detection (the manual's 9.5): sk_tracking/Alarm on ``alarm`` and the sway on ``fall/cmd_vel``.

While the person is fallen the alarm sounds (active, the manual's 1000 Hz pattern) and
the robot sways forward and back at ``sway_speed_mps``; when they are up again one
clear beep (inactive alarm with the 1900 Hz pattern) and a zero Twist. The sway also
stops when landmarks stop arriving for ``timeout_s`` and on shutdown.

``alarm`` is latched and starts with an inactive, silent Alarm (frequency 0), so a
late subscriber (``rostopic echo -n1 alarm``) learns the state at once. The sway's
topic is the node's own (``fall/cmd_vel``), not the global ``cmd_vel``: two demos
started together do not fight over one base; remap it to drive a base.
"""

import threading

import rospy
from geometry_msgs.msg import Twist

from sk_tracking.core.params import ParameterError, Params
from sk_tracking.msg import Alarm, Holistic
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.params import build_or_exit, private_lookup
from sk_tracking.rules.body import BodyRuleError
from sk_tracking.rules.fall import CLEAR_BEEP, FALL_ALARM, FallDetector, Sway

CMD_VEL_TOPIC = 'fall/cmd_vel'
SILENT = (0.0, 0.0, 0.0, 0)  # no tone: the state before the first fall


#: This node's private parameters (typed reads that name the parameter on a bad value).
PARAMS = Params(private_lookup)


def alarm_msg(pattern, active):
    msg = Alarm()
    msg.header.stamp = rospy.Time.now()
    msg.active = active
    msg.frequency_hz, msg.on_time_s, msg.off_time_s, msg.repeat = pattern
    return msg


class FallDetectorNode:
    def __init__(self):
        self.detector = FallDetector(margin_px=PARAMS.number('margin_px', 120.0, 0.0),
                                     tilted_deg=PARAMS.number('tilted_deg', 35.0, 0.0, 180.0),
                                     lying_deg=PARAMS.number('lying_deg', 60.0, 0.0, 180.0),
                                     min_visibility=PARAMS.number('min_visibility', 0.5, 0.0, 1.0))
        self.sway = Sway(PARAMS.number('sway_speed_mps', 0.2, 0.0), PARAMS.number('sway_half_period_s', 0.2, 0.01))
        self.timeout_s = PARAMS.number('timeout_s', 1.0, 0.05)
        self.reader = HolisticReader(('pose',))
        self.lock = threading.Lock()
        self.fallen = False
        self.last_msg_s = None
        self.alarm_pub = rospy.Publisher('alarm', Alarm, queue_size=10, latch=True)
        self.cmd_pub = rospy.Publisher(CMD_VEL_TOPIC, Twist, queue_size=1)
        self.alarm_pub.publish(alarm_msg(SILENT, False))
        rospy.Subscriber('H_Topic', Holistic, self._on_holistic, queue_size=1, buff_size=2 ** 20)
        self.timer = rospy.Timer(rospy.Duration(0.05), self._on_timer)

    def _on_holistic(self, msg):
        read = self.reader.read_or_warn(msg, 'H_Topic')
        if read is None or msg.width == 0 or msg.height == 0:
            return
        with self.lock:
            self.last_msg_s = rospy.get_time()
            was = self.fallen
            self.fallen = self.detector.update(read[1].get('pose'), msg.width, msg.height)
            changed = was != self.fallen
        if changed:
            rospy.loginfo('person %s', 'fallen: alarm' if self.fallen else 'up again')
            self.alarm_pub.publish(alarm_msg(FALL_ALARM if self.fallen else CLEAR_BEEP, self.fallen))

    def _on_timer(self, _event):
        now = rospy.get_time()
        with self.lock:
            stale = self.last_msg_s is None or now - self.last_msg_s > self.timeout_s
            active = self.fallen and not stale
            speed = self.sway.linear_x(now, active)
            send = active or self._moving
            self._moving = active
        if send:
            twist = Twist()
            twist.linear.x = speed
            self.cmd_pub.publish(twist)

    _moving = False

    def stop(self):
        self.timer.shutdown()
        self.cmd_pub.publish(Twist())
        rospy.sleep(0.2)  # let the zero leave before the node goes


def main():
    rospy.init_node('fall_detector')
    node = build_or_exit(FallDetectorNode, (ParameterError, BodyRuleError))
    rospy.on_shutdown(node.stop)
    rospy.spin()


if __name__ == '__main__':
    main()
