#!/usr/bin/env python3
"""Records topics to ``DATA_DIR/PROJECT_<date>.bag`` with Debian's ``rosbag record``, after
checking that name like every other file the package writes.

Usage (``record.launch bag:=true``; ``demo.launch bag:=true`` in video time)::

    bag_recorder.py [--video-time] DATA_DIR PROJECT TOPIC [TOPIC ...]

Not a node with parameters of its own: launch files hand it arguments. The project must
be a plain file name (``../x`` would put the bag outside the data directory) and the data
directory usable; otherwise one line naming ``project`` or ``data_dir`` and exit code 2
(``sk_tracking.ros.params.build_or_exit``), before anything is written. Then the data
directory is created and this process becomes ``rosbag record -o DATA_DIR/PROJECT TOPIC...`` (with
roslaunch's name and remapping arguments), which writes ``.bag.active`` while
recording and renames it to ``.bag`` when it stops.

With ``--video-time`` (a run replayed in video time) it records the topics itself,
inside the publisher's lockstep (sk_tracking.ros.lockstep_recorder): it acknowledges on
``~recorded`` what the bag holds, and the publisher, with ``/bag_recorder/recorded`` in its
``sync_topics``, starts frame 0 once the recorder is connected to every topic and each next
frame once the last is written. So the bag holds the whole run, first frames included,
which ``rosbag record`` (connecting on its own time) does not promise. The bag's name is
the same; every recorded topic with a std_msgs/Header is waited for, so record only topics
that publish at every frame (H_Topic, odom) this way. A bag that cannot be created: one
line and exit code 1.
"""

import os
import sys
from typing import List

import rospy

from sk_tracking.core.params import ParameterError
from sk_tracking.core.paths import PathError, check_data_dir, make_parent
from sk_tracking.data.project import DatasetError, bag_prefix
from sk_tracking.ros.params import build_or_exit, init_node

VIDEO_TIME_FLAG = '--video-time'
USAGE = 'bag_recorder.py: usage: bag_recorder.py [%s] DATA_DIR PROJECT TOPIC [TOPIC ...]' % VIDEO_TIME_FLAG


def bag_path_prefix(data_dir, project):
    """The bag's ``-o`` prefix, its folder made.

    Raises:
        ParameterError: naming ``data_dir`` or ``project`` when the bag would not go
            into a usable data directory.
    """
    try:
        check_data_dir(os.path.expanduser(data_dir))
    except PathError as exc:
        raise ParameterError('parameter data_dir: %s' % exc) from None
    try:
        prefix = bag_prefix(data_dir, project)
        make_parent(prefix)  # rosbag record does not create folders
    except (DatasetError, PathError) as exc:
        raise ParameterError('parameter project: %s' % exc) from None
    return prefix


def record_in_lockstep(prefix: str, topics: List[str]) -> int:
    """Records ``topics`` under ``prefix`` inside the video-time lockstep until shutdown; the exit code."""
    from sk_tracking.data.bags import BagError, BagWriter
    from sk_tracking.ros.lockstep_recorder import LockstepRecorder
    init_node('bag_recorder')
    try:
        writer = BagWriter(prefix)
    except BagError as exc:
        rospy.logfatal('%s: %s', rospy.get_name(), exc)
        return 1
    recorder = LockstepRecorder(writer, topics)
    rospy.on_shutdown(recorder.close)
    rospy.spin()
    recorder.close()
    return 0


def main(argv):
    args = rospy.myargv(argv)[1:]
    ros_args = [a for a in argv[1:] if a not in args]  # __name:=, __log:=, remappings
    video_time = bool(args) and args[0] == VIDEO_TIME_FLAG
    if video_time:
        args = args[1:]
    if len(args) < 3:
        print(USAGE, file=sys.stderr)
        return 2
    data_dir, project, topics = args[0], args[1], args[2:]
    prefix = build_or_exit(lambda: bag_path_prefix(data_dir, project))
    if video_time:
        return record_in_lockstep(prefix, topics)
    command = ['rosbag', 'record', '-o', prefix] + topics + ros_args
    os.execvp(command[0], command)


if __name__ == '__main__':
    sys.exit(main(sys.argv))
