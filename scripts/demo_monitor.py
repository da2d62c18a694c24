#!/usr/bin/env python3
"""Watches a run of the main job and writes what happened when it is over.

Records frames on ``H_Topic``, gestures on ``gesture`` and the base's ``odom``; saves a
few annotated frames from ``gesture_image`` (one whenever the action changes). The run
is over when landmarks have stopped arriving for ``idle_end_s`` (the publisher ended)
or after ``max_duration_s``; then summary.txt/.json and path.png go to ``out_dir``, the
summary is printed, and the node exits (the demo launch file ends with it).
"""

import os
import sys
import threading

import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image

from sk_tracking.demo_report import RunLog, yaw_from_quaternion
from sk_tracking.msg import Gesture, Holistic
from sk_tracking.params import ParameterError, parse_float
from sk_tracking.ros.params import private_lookup, MISSING


def param(name, default):
    value = private_lookup(name)
    return default if value is MISSING else value


class DemoMonitor:
    def __init__(self, out_dir, idle_end_s, max_frames_saved):
        self.out_dir = out_dir
        self.idle_end_s = idle_end_s
        self.max_frames_saved = max_frames_saved
        self.log = RunLog()
        self.lock = threading.Lock()
        self.last_frame_t = None
        self.last_action = None
        self.want_snapshot = True
        self.saved = []
        self.bridge = None
        os.makedirs(os.path.join(out_dir, 'frames'), exist_ok=True)
        rospy.Subscriber('H_Topic', Holistic, self.on_holistic, queue_size=50)
        rospy.Subscriber('gesture', Gesture, self.on_gesture, queue_size=50)
        rospy.Subscriber('odom', Odometry, self.on_odom, queue_size=50)
        rospy.Subscriber('gesture_image', Image, self.on_image, queue_size=1, buff_size=2 ** 24)

    def on_holistic(self, msg):
        with self.lock:
            self.last_frame_t = rospy.get_time()
            self.log.add_frame(msg.header.stamp.to_sec(), any(msg.present))

    def on_gesture(self, msg):
        with self.lock:
            self.log.add_gesture(rospy.get_time(), msg.name, msg.action, msg.probability)
            if msg.action != self.last_action:
                self.want_snapshot = True
            self.last_action = msg.action

    def on_odom(self, msg):
        q = msg.pose.pose.orientation
        with self.lock:
            self.log.add_pose(rospy.get_time(), msg.pose.pose.position.x, msg.pose.pose.position.y,
                              yaw_from_quaternion(q.x, q.y, q.z, q.w))

    def on_image(self, msg):
        with self.lock:
            if not self.want_snapshot or len(self.saved) >= self.max_frames_saved:
                return
            self.want_snapshot = False
            action = self.last_action or 'none'
        import cv2
        if self.bridge is None:
            from cv_bridge import CvBridge
            self.bridge = CvBridge()
        path = os.path.join(self.out_dir, 'frames', 'frame_%02d_%s.png' % (len(self.saved), action))
        cv2.imwrite(path, self.bridge.imgmsg_to_cv2(msg, desired_encoding='bgr8'))
        self.saved.append(path)

    def finished(self):
        with self.lock:
            return self.last_frame_t is not None and rospy.get_time() - self.last_frame_t > self.idle_end_s

    def write(self, extra_lines):
        with self.lock:
            text = self.log.write(self.out_dir, extra_lines)
        print('\n=== sk_tracking demo: what happened ===\n%s\nwritten to %s (summary.txt, path.png, '
              '%d annotated frames in frames/)\n' % (text, self.out_dir, len(self.saved)), flush=True)


def main():
    rospy.init_node('demo_monitor')
    try:
        out_dir = os.path.abspath(os.path.expanduser(str(param('out_dir', 'demo_results'))))
        idle_end_s = parse_float(param('idle_end_s', 2.5), 'idle_end_s', minimum=0.1)
        max_duration_s = parse_float(param('max_duration_s', 300.0), 'max_duration_s', minimum=1.0)
        max_frames_saved = int(parse_float(param('max_frames_saved', 6), 'max_frames_saved', minimum=0))
    except ParameterError as exc:
        rospy.logfatal('demo_monitor: %s', exc)
        return 2
    extra = [str(line) for line in param('intro_lines', [])]
    monitor = DemoMonitor(out_dir, idle_end_s, max_frames_saved)
    start = rospy.get_time()
    rate = rospy.Rate(10)
    while not rospy.is_shutdown() and not monitor.finished():
        if rospy.get_time() - start > max_duration_s:
            rospy.logwarn('demo_monitor: %.0f s passed; ending the run', max_duration_s)
            break
        rate.sleep()
    monitor.write(extra)
    return 0


if __name__ == '__main__':
    sys.exit(main())
