#!/usr/bin/env python3
"""Puts /use_sim_time back when its launch ends (launch/sim_time.launch starts it).

    sim_time_restore.py --previous   print what /use_sim_time holds now, as one line
                                     (the launch's <param command=...>, read before
                                     roslaunch sets any parameter)
    as a node: ~previous (that line), ~value (what the launch set); on shutdown
    (the launch's end or Ctrl-C) /use_sim_time gets its old value back, or is
    deleted when it was not set, unless it holds something else by then.

A bad parameter: one fatal line naming it, exit 2.
"""

import sys


def main(argv):
    if argv[1:] == ['--previous']:
        # While roslaunch reads the file: no rospy node, only the master's answer.
        from sk_tracking.ros.sim_time import previous_line
        print(previous_line())
        return 0
    import rospy
    from sk_tracking.core.param_restore import restore_config
    from sk_tracking.ros.params import build_or_exit, init_node, private_lookup
    from sk_tracking.ros.sim_time import SimTimeRestore
    init_node('sim_time_restore')
    previous, value = build_or_exit(lambda: restore_config(private_lookup))
    SimTimeRestore(previous, value)
    rospy.spin()
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
