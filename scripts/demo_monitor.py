#!/usr/bin/env python3
"""Watches a run of the main job and writes what happened when it is over.

Records frames on ``H_Topic``, gestures on ``gesture`` and the base's ``odom``, each at
its header stamp (video time in a replay); saves a few annotated frames from
``gesture_image`` (one for each new action that holds 5 frames). The run is over when the
landmark publisher has gone, when landmarks have stopped arriving for ``idle_end_s``
wall seconds (/clock stands still then), or after ``max_duration_s`` wall seconds (``inf``, ``.inf``
in YAML: no such limit, the run ends when landmarks stop); then summary.txt/.json and
path.png go to ``out_dir``, the summary is printed, and the node exits; with ``end_launch``
true (demo.launch) it then ends its roslaunch as Ctrl-C would, also when it refuses its
parameters, so a normal end is no "REQUIRED process has died" banner and exit 0.

With ``performance`` (a performance file), ``actions`` (the action map) and the robot's
speeds (``linear_speed_mps``, ``angular_speed_radps`` of the ``robot_config`` file, read
strictly as robot control reads it; ``robot/linear_speed_mps`` and
``robot/angular_speed_radps`` override it), the summary and the plot set
the planned path beside the driven one, segment by segment. Messages stamped before
``ignore_before_s`` (the video-time publisher's start-up probes) are not counted. Each
landmark message is acknowledged on ``~seen`` (std_msgs/Header) once all its
subscriptions are connected, so a video-time publisher can wait for the monitor too.

With ``train_report`` (``train --report-json``) and ``held_back`` (``evaluate --json`` on
frames held back from training), the summary also says how the model did on its random
training split and on frames it never saw (``sk_tracking.demo.report.model_figures``).
"""

import math
import os
import sys
import threading
import time

import rospkg
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from std_msgs.msg import Header

from sk_tracking.control.planned_path import planned_path_config
from sk_tracking.core import paths
from sk_tracking.core.params import ParameterError
from sk_tracking.demo.monitor_config import MONITOR_PARAMETERS, monitor_config
from sk_tracking.demo.report import RunLog, yaw_from_quaternion
from sk_tracking.msg import Gesture, Holistic
from sk_tracking.ros.image_source import TopicImageError, to_bgr
from sk_tracking.ros.launch_end import end_launch
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup

SNAPSHOT_AFTER_FRAMES = 5  # an action held this many frames gets its annotated frame saved
PUBLISHER_GONE_S = 0.5  # the publisher's last messages are in once it has disconnected


#: Odometry farther than this from the origin is not a base's (a broken or hostile publisher).
MAX_POSITION_M = 1e6


def stamp_or_now(header):
    stamp = header.stamp.to_sec()
    return stamp if stamp > 0 else rospy.get_time()


class DemoMonitor:
    def __init__(self, out_dir, idle_end_s, max_frames_saved, plan=None, ignore_before_s=0.0, model=None):
        self.out_dir = out_dir
        self.idle_end_s = idle_end_s
        self.max_frames_saved = max_frames_saved
        self.ignore_before_s = ignore_before_s
        self.log = RunLog(plan, model)
        self.lock = threading.Lock()
        self.last_frame_t = None
        self.last_action = None
        self.same_action_count = 0
        self.saved_action = None
        self.want_snapshot = False
        self.saved = []
        self.bridge = None
        paths.make_parent(os.path.join(out_dir, 'frames', 'frame.png'))
        self.seen_pub = rospy.Publisher('~seen', Header, queue_size=100)
        self.subs = [rospy.Subscriber('H_Topic', Holistic, self.on_holistic, queue_size=50),
                     rospy.Subscriber('gesture', Gesture, self.on_gesture, queue_size=50),
                     rospy.Subscriber('odom', Odometry, self.on_odom, queue_size=50)]
        rospy.Subscriber('gesture_image', Image, self.on_image, queue_size=1, buff_size=2 ** 24)

    def on_holistic(self, msg):
        t = stamp_or_now(msg.header)
        with self.lock:
            self.last_frame_t = time.monotonic()
            if t >= self.ignore_before_s:
                self.log.add_frame(t, any(msg.present))
        if all(sub.get_num_connections() > 0 for sub in self.subs):
            self.seen_pub.publish(msg.header)

    def on_gesture(self, msg):
        t = stamp_or_now(msg.header)
        if t < self.ignore_before_s:
            return
        with self.lock:
            self.log.add_gesture(t, msg.name, msg.action, msg.probability)
            self.same_action_count = self.same_action_count + 1 if msg.action == self.last_action else 1
            self.last_action = msg.action
            # One picture per action that held a few frames, not one per flicker.
            if self.same_action_count == SNAPSHOT_AFTER_FRAMES and msg.action != self.saved_action:
                self.want_snapshot = True

    def on_odom(self, msg):
        t = stamp_or_now(msg.header)
        if t < self.ignore_before_s:
            return  # the base at rest while the publisher's probes connect the chain
        q, p = msg.pose.pose.orientation, msg.pose.pose.position
        if not all(math.isfinite(v) for v in (q.x, q.y, q.z, q.w)) or \
                not all(math.isfinite(v) and abs(v) <= MAX_POSITION_M for v in (p.x, p.y)):
            # The path plot refuses them (its limits become NaN or infinite).
            rospy.logwarn_throttle(5.0, 'dropping odometry with a non-finite or far-off pose')
            return
        with self.lock:
            self.log.add_pose(t, msg.pose.pose.position.x, msg.pose.pose.position.y,
                              yaw_from_quaternion(q.x, q.y, q.z, q.w))

    def on_image(self, msg):
        with self.lock:
            if not self.want_snapshot or len(self.saved) >= self.max_frames_saved:
                return
            self.want_snapshot = False
            self.saved_action = self.last_action
            action = self.last_action or 'none'
        import cv2
        if self.bridge is None:
            from cv_bridge import CvBridge
            self.bridge = CvBridge()
        try:
            image = to_bgr(self.bridge, msg)
        except TopicImageError as exc:
            rospy.logwarn_throttle(5.0, 'no snapshot: the gesture image is unusable: %s' % exc)
            return
        path = os.path.join(self.out_dir, 'frames', 'frame_%02d_%s.png' % (len(self.saved), action))
        ok, png = cv2.imencode('.png', image)
        try:
            if not ok:
                raise paths.WriteError('cannot encode %s as PNG' % path)
            paths.atomic_write_bytes(path, png.tobytes())
        except paths.WriteError as exc:
            rospy.logwarn_throttle(5.0, 'no snapshot: %s' % exc)
            return
        self.saved.append(path)

    def finished(self):
        """True once landmarks stopped: idle_end_s without any, or the publisher has gone."""
        with self.lock:
            if self.last_frame_t is None:
                return False
            idle_s = time.monotonic() - self.last_frame_t
        publisher_gone = self.subs[0].get_num_connections() == 0
        return idle_s > self.idle_end_s or (publisher_gone and idle_s > PUBLISHER_GONE_S)

    def write(self, extra_lines):
        with self.lock:
            text = self.log.write(self.out_dir, extra_lines)
        print('\n=== sk_tracking demo: what happened ===\n%s\nwritten to %s (summary.txt, path.png, '
              '%d annotated frames in frames/)\n' % (text, self.out_dir, len(self.saved)), flush=True)


def main():
    init_node('demo_monitor')
    try:
        return run()
    finally:
        # demo.launch: the run's end (written, or refused at start) ends the launch as Ctrl-C
        # would; a required node's normal exit is reported by roslaunch as a death. Once
        # shutdown is under way (Ctrl-C, rosnode kill) the launch is ending already.
        if wants_end_launch() and not rospy.core.is_shutdown_requested():
            end_launch('demo run over')


def wants_end_launch():
    """The ``end_launch`` parameter; False when it is bad (the node has refused it already)."""
    try:
        return MONITOR_PARAMETERS.read(private_lookup, ['end_launch']).end_launch
    except ParameterError:
        return False


def run():
    config, plan = build_or_exit(lambda: (monitor_config(private_lookup, rospkg.get_ros_home()),
                                          planned_path_config(private_lookup)))
    monitor = DemoMonitor(config.out_dir, config.idle_end_s, config.max_frames_saved, plan,
                          config.ignore_before_s, config.model)
    # Wall clock: in a replay /clock stands still once the publisher has ended.
    start = time.monotonic()
    while not rospy.is_shutdown() and not monitor.finished():
        if time.monotonic() - start > config.max_duration_s:
            rospy.logwarn('demo_monitor: %.0f s passed; ending the run', config.max_duration_s)
            break
        time.sleep(0.1)
    monitor.write(config.intro_lines)
    return 0


if __name__ == '__main__':
    sys.exit(main())
