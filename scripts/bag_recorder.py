#!/usr/bin/env python3
"""Records topics to ``DATA_DIR/PROJECT_<date>.bag`` with Debian's ``rosbag record``, after
checking that name like every other file the package writes.

Usage (``record.launch bag:=true``)::

    bag_recorder.py DATA_DIR PROJECT TOPIC [TOPIC ...]

Not a node with parameters of its own: launch files hand it arguments, and it runs
without a master. The project must be a plain file name (``../x`` would put the bag
outside the data directory) and the data directory usable; otherwise one line naming
``project`` or ``data_dir`` and exit code 2 (``sk_tracking.ros.params.build_or_exit``),
before anything is written. Then the data directory is
created and this process becomes ``rosbag record -o DATA_DIR/PROJECT TOPIC...`` (with
roslaunch's name and remapping arguments), which writes ``.bag.active`` while
recording and renames it to ``.bag`` when it stops.
"""

import os
import sys

import rospy

from sk_tracking.core.params import ParameterError
from sk_tracking.core.paths import PathError, check_data_dir, make_parent
from sk_tracking.data.project import DatasetError, bag_prefix
from sk_tracking.ros.params import build_or_exit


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


def main(argv):
    args = rospy.myargv(argv)[1:]
    ros_args = [a for a in argv[1:] if a not in args]  # __name:=, __log:=, remappings
    if len(args) < 3:
        print('bag_recorder.py: usage: bag_recorder.py DATA_DIR PROJECT TOPIC [TOPIC ...]', file=sys.stderr)
        return 2
    data_dir, project, topics = args[0], args[1], args[2:]
    prefix = build_or_exit(lambda: bag_path_prefix(data_dir, project))
    command = ['rosbag', 'record', '-o', prefix] + topics + ros_args
    os.execvp(command[0], command)


if __name__ == '__main__':
    sys.exit(main(sys.argv))
