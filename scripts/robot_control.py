#!/usr/bin/env python3
"""Drives a mobile base from sk_tracking/Gesture messages on ``gesture``.

Acts on each message's ``action`` (GO, BACK, LEFT, RIGHT; anything else stops), so any
gesture source can drive it. geometry_msgs/Twist goes out at ``rate_hz`` on every topic
of ``cmd_vel_topics`` while the base moves; a zero Twist goes out when gestures stop
arriving for ``timeout_s`` (a dead source is the same as stop), when the gesture name is
"" (nobody in view), and on shutdown. All decisions live in sk_tracking.robot_control.
A bad parameter ends the node with exit code 2.

With use_sim_time (video-time replays, sk_tracking.video_time) time is ROS time: each
gesture is applied and ticked at its own header stamp, then acknowledged on ``~acted``
(geometry_msgs/TwistStamped: the gesture's header and the command in force after it,
zero when silent), and the free-running tick only enforces the watchdog, so the
commands depend on the frames alone and not on the machine's speed. A simulator that
follows /clock takes its command from ``~acted``: stamp and value on one connection.
"""

import sys
import threading
import time

import rospy
from geometry_msgs.msg import Twist, TwistStamped

from sk_tracking.msg import Gesture
from sk_tracking.robot_control import RobotControl, robot_control_config
from sk_tracking.ros.params import build_or_exit, private_lookup

SHUTDOWN_FLUSH_S = 0.3  # rospy publishes asynchronously: let the last zero leave


def to_twist(velocity):
    twist = Twist()
    twist.linear.x = velocity.linear_mps
    twist.angular.z = velocity.angular_radps
    return twist


class RobotControlNode:
    """Wires RobotControl to the gesture topic and the cmd_vel publishers."""

    def __init__(self, config):
        self.config = config
        self.publishers = [rospy.Publisher(topic, Twist, queue_size=1) for topic in config.cmd_vel_topics]
        self.sim_time = bool(rospy.get_param('/use_sim_time', False))
        self.ack_pub = rospy.Publisher('~acted', TwistStamped, queue_size=100) if self.sim_time else None
        self.control = RobotControl(
            self._publish, linear_speed_mps=config.linear_speed_mps,
            angular_speed_radps=config.angular_speed_radps, max_linear_mps=config.max_linear_mps,
            max_angular_radps=config.max_angular_radps,
            max_linear_accel_mps2=config.max_linear_accel_mps2,
            max_angular_accel_radps2=config.max_angular_accel_radps2, timeout_s=config.timeout_s,
            rate_hz=config.rate_hz, stop_repeats=config.stop_repeats,
            clock=rospy.get_time if self.sim_time else time.monotonic,
            warn=lambda message: rospy.logwarn_throttle(2.0, message))
        self._last_reason = None
        self._reason_lock = threading.Lock()
        rospy.on_shutdown(self._on_shutdown)
        self.subscriber = rospy.Subscriber('gesture', Gesture, self._on_gesture, queue_size=10)

    def _publish(self, velocity):
        twist = to_twist(velocity)
        for publisher in self.publishers:
            publisher.publish(twist)

    def _on_gesture(self, msg):
        if self.ack_pub is None:
            self.control.apply_gesture(msg.name, msg.action)
            return
        # Video time: act and tick at the frame's own time, then tell the publisher.
        now_s = msg.header.stamp.to_sec() or rospy.get_time()
        self.control.apply_gesture(msg.name, msg.action, now=now_s)
        velocity = self.control.publish_once_in_cmd_vel(now_s)  # None: silent, i.e. stopped
        ack = TwistStamped(header=msg.header)
        if velocity is not None:
            ack.twist = to_twist(velocity)
        self.ack_pub.publish(ack)

    def spin(self):
        """Ticks at rate_hz on the wall clock, so a stalled /clock cannot freeze the watchdog."""
        rospy.loginfo('robot control: gesture -> %s at %.1f Hz, timeout %.2f s, %.2f m/s, %.2f rad/s',
                      ', '.join(rospy.resolve_name(t) for t in self.config.cmd_vel_topics),
                      self.config.rate_hz, self.config.timeout_s, self.config.linear_speed_mps,
                      self.config.angular_speed_radps)
        period_s = 1.0 / self.config.rate_hz
        next_s = time.monotonic()
        while not rospy.is_shutdown():
            # In video time the gestures tick (above); here only the watchdog may act, so a
            # tick racing a /clock step cannot change the path.
            if not self.sim_time or self.control.watchdog.expired():
                self.control.publish_once_in_cmd_vel()
            self._log_stop_reason()
            next_s += period_s
            delay_s = next_s - time.monotonic()
            if delay_s > 0:
                time.sleep(delay_s)
            else:
                next_s = time.monotonic()  # fell behind: do not burst to catch up

    def _log_stop_reason(self):
        reason = self.control.stop_reason
        with self._reason_lock:
            if reason != self._last_reason:
                self._last_reason = reason
                if reason != 'not started':
                    rospy.loginfo('robot control: stopped (%s)', reason)

    def _on_shutdown(self):
        # Client shutdown hooks run before rospy closes its publishers.
        self.control.shutdown()
        time.sleep(SHUTDOWN_FLUSH_S)


def main():
    rospy.init_node('robot_control')
    config = build_or_exit(lambda: robot_control_config(private_lookup))
    RobotControlNode(config).spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
