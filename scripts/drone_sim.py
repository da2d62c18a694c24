#!/usr/bin/env python3
"""A simulated drone: takes ``takeoff``, ``land``, ``emergency``, ``flip`` and ``drone/cmd_vel``.

Publishes ``drone_state`` (std_msgs/String: landed or flying, latched), ``drone_events``
(std_msgs/String per executed command: takeoff, land, emergency, "flip l") and
``drone/odom`` (nav_msgs/Odometry, frames ``odom_frame`` -> ``base_frame``, default
``drone/odom`` -> ``drone/base_link``) at ``rate_hz``. The drone's topics and frames are
its own so that the ground simulator's ``odom`` / ``base_link`` stay the Husky's.

A device, so its settings have the safety layer's hard bounds (a drone's maxima for the
speeds and the height, the watchdog's bound for ``cmd_timeout_s``); it steps on the wall
clock (time.sleep), so a stalled or backwards /clock never freezes or kills it, and its
own ``cmd_timeout_s`` stops a drone whose commands stop.
"""

import math
import threading
import time

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty, String

from sk_tracking.control.drone_commands import DroneConfigError
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
from sk_tracking.sim.device_config import drone_sim_config

CMD_VEL_TOPIC = 'drone/cmd_vel'
ODOM_TOPIC = 'drone/odom'


class DroneSimNode:
    def __init__(self, config):
        self.drone = config.drone
        self.rate_hz = config.rate_hz
        self.odom_frame, self.base_frame = config.odom_frame, config.base_frame
        self.lock = threading.Lock()
        self.n_events = 0
        self.state_pub = rospy.Publisher('drone_state', String, queue_size=1, latch=True)
        self.event_pub = rospy.Publisher('drone_events', String, queue_size=20)
        self.odom_pub = rospy.Publisher(ODOM_TOPIC, Odometry, queue_size=5)
        rospy.Subscriber('takeoff', Empty, lambda _m: self.act(self.drone.takeoff))
        rospy.Subscriber('land', Empty, lambda _m: self.act(self.drone.land))
        rospy.Subscriber('emergency', Empty, lambda _m: self.act(self.drone.emergency))
        rospy.Subscriber('flip', String, self.on_flip)
        rospy.Subscriber(CMD_VEL_TOPIC, Twist, self.on_cmd_vel, queue_size=1)
        self.state_pub.publish(String(data=self.drone.state))

    def act(self, fn, *args):
        with self.lock:
            fn(*args)
            new = self.drone.events[self.n_events:]
            self.n_events = len(self.drone.events)
            state = self.drone.state
        for event in new:
            rospy.loginfo('drone: %s', event)
            self.event_pub.publish(String(data=event))
        self.state_pub.publish(String(data=state))

    def on_flip(self, msg):
        try:
            self.act(self.drone.flip, msg.data)
        except DroneConfigError as exc:
            rospy.logwarn_throttle(5.0, 'dropping flip: %s' % exc)

    def on_cmd_vel(self, msg):
        values = (msg.linear.x, msg.linear.y, msg.linear.z, msg.angular.x, msg.angular.y, msg.angular.z)
        if not all(math.isfinite(v) for v in values):
            rospy.logwarn_throttle(5.0, 'dropping non-finite cmd_vel')
            return
        with self.lock:
            self.drone.command_velocity(values[:3], values[3:])

    def spin(self):
        dt_s = 1.0 / self.rate_hz
        next_s = time.monotonic()
        while not rospy.is_shutdown():
            with self.lock:
                self.drone.step(dt_s)
                position, yaw, (lin, ang) = list(self.drone.position), self.drone.yaw, self.drone.velocity
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id, odom.child_frame_id = rospy.Time.now(), self.odom_frame, self.base_frame
            p = odom.pose.pose
            p.position.x, p.position.y, p.position.z = position
            p.orientation.z, p.orientation.w = math.sin(yaw / 2.0), math.cos(yaw / 2.0)
            t = odom.twist.twist
            (t.linear.x, t.linear.y, t.linear.z), (t.angular.x, t.angular.y, t.angular.z) = lin, ang
            self.odom_pub.publish(odom)
            # Wall-clock steps: rospy.Rate sleeps on ROS time, which under use_sim_time
            # stalls with /clock or raises when it goes back.
            next_s = max(next_s + dt_s, time.monotonic() - dt_s)
            time.sleep(max(next_s - time.monotonic(), 0.0))


def main():
    init_node('drone_sim')
    DroneSimNode(build_or_exit(lambda: drone_sim_config(private_lookup))).spin()


if __name__ == '__main__':
    main()
