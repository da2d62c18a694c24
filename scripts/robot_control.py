#!/usr/bin/env python3
"""Drives a mobile base from sk_tracking/Gesture messages on ``gesture``.

Acts on each message's ``action`` (GO, BACK, LEFT, RIGHT; anything else stops), so any
gesture source can drive it. geometry_msgs/Twist goes out at ``rate_hz`` on every topic
of ``cmd_vel_topics`` while the base moves; a zero Twist goes out when gestures stop
arriving for ``timeout_s`` (a dead source is the same as stop), when the gesture name is
"" (nobody in view), and on shutdown. All decisions live in sk_tracking.control.robot_control.
It never publishes more than ``rate_hz`` Twists a second (plus one immediate stop a
second), however fast gestures arrive.
A bad parameter (a value beyond its hard bound included) ends the node with exit code 2.

``robot_config`` names a robot YAML (config/robots/*.yaml), read strictly by
sk_tracking.control.robot_config (a duplicate key, an anchor or an unknown key ends the node
with exit code 2, naming the file and line); parameters set on the node itself override
the file's values.

With use_sim_time (video-time replays, sk_tracking.perception.video_time) time is ROS time: each
gesture is applied and ticked at its own header stamp, then acknowledged on ``~acted``
(geometry_msgs/TwistStamped: the gesture's header and the command in force after it,
zero when silent), and the free-running tick only enforces the watchdog, so the
commands depend on the frames alone and not on the machine's speed. A simulator that
follows /clock takes its command from ``~acted``: stamp and value on one connection.
Whatever /clock does, no gesture for ``sync_timeout_s`` of wall time stops the base (the
wall-clock backstop, for a replay whose /clock publisher died).

``queue_size`` is the gesture subscriber's queue: 10 live, 100 under use_sim_time (a
replay such as ``rosbag play --clock``: no gesture dropped), at most 1000; it is the
node's, not the robot's, so a robot YAML cannot set it.

Speeds and limits can be changed while it runs through dynamic_reconfigure in ``~``
(``dynparam set /robot_control max_linear_mps 0.2``), never above the configured values;
its state (moving or stopped and why, rates, last gesture age) goes out on /diagnostics.
"""

import sys
import threading
import time

import rospy
from geometry_msgs.msg import Twist, TwistStamped

from sk_tracking.control.robot_config import robot_config_lookup
from sk_tracking.control.robot_control import RobotControl
from sk_tracking.control.robot_control_config import robot_control_config
from sk_tracking.msg import Gesture
from sk_tracking.ros.diagnostics import Diagnostics
from sk_tracking.ros.guard import GuardLoop, input_time, throttled_warn
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.ros.reconfigure import ReconfigureServer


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
            rate_hz=config.rate_hz, stop_repeats=config.stop_repeats, sync_timeout_s=config.sync_timeout_s,
            clock=rospy.get_time if self.sim_time else time.monotonic, wall_clock=time.monotonic,
            warn=throttled_warn())
        self._last_reason = None
        self._reason_lock = threading.Lock()
        # The one safety layer's loop: ticks on the wall clock, the backstop, the last
        # zero on shutdown (never waiting on ROS time).
        self.loop = GuardLoop(self.control.guard, tick=self._tick, on_start=self._log_start, name='robot_control_tick')
        self.reconfigure = ReconfigureServer(self.control.tunables(), lambda values: self.control.tune(**values),
                                             lambda: {t.name: t.value for t in self.control.tunables()},
                                             what='robot control')
        self.diagnostics = Diagnostics([('velocity output', self.control.status)],
                                       hardware_id=','.join(p.resolved_name for p in self.publishers))
        # In a replay (use_sim_time) a queue long enough for every gesture of a bag.
        self.subscriber = rospy.Subscriber('gesture', Gesture, self._on_gesture, queue_size=config.queue_size)

    def _publish(self, velocity):
        twist = to_twist(velocity)
        for publisher in self.publishers:
            publisher.publish(twist)

    def _on_gesture(self, msg):
        if self.ack_pub is None:
            self.control.apply_gesture(msg.name, msg.action)
            return
        # Video time: act and tick at the frame's own time, then tell the publisher. A
        # stamp in the future counts as now (a GO stamped an hour ahead would feed the
        # watchdog for an hour).
        now_s = input_time(msg.header.stamp)
        self.control.apply_gesture(msg.name, msg.action, now=now_s)
        velocity = self.control.publish_once_in_cmd_vel(now_s)  # None: silent, i.e. stopped
        ack = TwistStamped(header=msg.header)
        if velocity is not None:
            ack.twist = to_twist(velocity)
        self.ack_pub.publish(ack)

    def spin(self):
        """Runs the ticks on the guard's wall-clock thread while the main thread only waits.

        Signal handlers run on the main thread; rospy's SIGINT/SIGTERM handler calls the
        master, and if the signal lands while the main thread is itself inside a master
        call (every rospy log line makes one) the two deadlock: the node hung on SIGTERM
        right after its start-up line and never sent its last zero. A main thread in
        rospy.spin() holds no such call.
        """
        self.loop.start()
        rospy.spin()

    def _log_start(self):
        """The start-up line, from the loop's thread (see spin)."""
        rospy.loginfo('robot control: gesture -> %s at %.1f Hz, timeout %.2f s, %.2f m/s, %.2f rad/s',
                      ', '.join(rospy.resolve_name(t) for t in self.config.cmd_vel_topics),
                      self.config.rate_hz, self.config.timeout_s, self.config.linear_speed_mps,
                      self.config.angular_speed_radps)

    def _tick(self):
        """One tick of the guard's loop (sk_tracking.ros.guard.GuardLoop, wall clock).

        In wall-clock mode the watchdog counts wall time. In video time it counts ROS time,
        so if /clock stops (the publisher is gone) the watchdog stops with it; the
        wall-clock backstop, checked by the loop after every tick, then stops the base after
        ``sync_timeout_s`` without a gesture (README, "What happens when"). In video time
        the gestures tick (_on_gesture); here only the watchdog may act, so a tick racing
        a /clock step cannot change the path.
        """
        if not self.sim_time or self.control.watchdog.expired():
            self.control.publish_once_in_cmd_vel()
        self._log_stop_reason()

    def _log_stop_reason(self):
        reason = self.control.stop_reason
        with self._reason_lock:
            if reason != self._last_reason:
                self._last_reason = reason
                if reason == 'not started':
                    return
                if rospy.core.is_shutdown_requested():
                    # Not through rospy (see _warn); stdout still reaches the screen or log.
                    print('robot control: stopped (%s)' % reason, flush=True)
                else:
                    rospy.loginfo('robot control: stopped (%s)', reason)


def main():
    init_node('robot_control')
    sim_time = bool(rospy.get_param('/use_sim_time', False))
    config = build_or_exit(lambda: robot_control_config(robot_config_lookup(private_lookup), rospy.resolve_name,
                                                        sim_time=sim_time))
    RobotControlNode(config).spin()
    return 0


if __name__ == '__main__':
    sys.exit(main())
