#!/usr/bin/env python3
"""dynamic_reconfigure's own ``dynparam`` tool, runnable where ``rosrun dynamic_reconfigure
dynparam`` is not: ``rosrun sk_tracking dynparam.py set /robot_control max_linear_mps 0.2``.

Debian installs ``dynparam`` (package python3-dynamic-reconfigure) without the package's
package.xml, so rospack cannot find ``dynamic_reconfigure``: ``rosrun`` does not find the
tool, and the tool itself stops at its first line, ``roslib.load_manifest(...)`` (a
ROS-1-era path set-up that its Python modules, on the system path already, do not need).
This runs that same tool with ``load_manifest`` a no-op for dynamic_reconfigure. With a
ros.org ROS Noetic, plain ``rosrun dynamic_reconfigure dynparam`` works and is the same.
"""

import os
import runpy
import sys

import roslib

#: Where the tool is: the workspaces catkin knows (ros.org installs), then Debian's path.
DEBIAN_DYNPARAM = '/usr/lib/dynamic_reconfigure/dynparam'


def find_dynparam():
    try:
        from catkin.find_in_workspaces import find_in_workspaces
        found = find_in_workspaces(['libexec'], project='dynamic_reconfigure', path='dynparam')
    except ImportError:
        found = []
    for path in found + [DEBIAN_DYNPARAM]:
        if os.path.isfile(path):
            return path
    return None


def main():
    path = find_dynparam()
    if path is None:
        sys.stderr.write('dynparam not found (install python3-dynamic-reconfigure)\n')
        return 1
    original = roslib.load_manifest

    def load_manifest(package_name, *args, **kwargs):
        if package_name == 'dynamic_reconfigure':
            return None
        return original(package_name, *args, **kwargs)
    roslib.load_manifest = load_manifest
    sys.argv[0] = path
    runpy.run_path(path, run_name='__main__')
    return 0


if __name__ == '__main__':
    sys.exit(main())
