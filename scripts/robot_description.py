#!/usr/bin/env python3
"""Prints a robot's URDF for ``robot_state_publisher`` (not a node: launch files run it
from ``<param command=...>``, as they would xacro).

    robot_description.py husky [--base-frame base_link]   the simulator's Husky, base_link the root
    robot_description.py xarm6                            the simulator's xarm6, link_base the root

The URDFs are pybullet_data's, read from the installed pybullet wheel at run time with
their mesh paths made absolute file:// URIs (see sk_tracking.sim.description). Exits 2
with one line on stderr when the description cannot be made (its DescriptionError is a
configuration error: ``sk_tracking.ros.params.build_or_exit``). Not a node: it runs
before the nodes start, with arguments, not parameters.
"""

import argparse
import sys

from sk_tracking.ros.params import build_or_exit
from sk_tracking.sim.description import DESCRIPTIONS


def main(argv=None):
    parser = argparse.ArgumentParser(prog='robot_description.py', description=__doc__.split('\n\n')[0])
    parser.add_argument('robot', choices=sorted(DESCRIPTIONS))
    parser.add_argument('--base-frame', default='base_link', help="husky: the root link's name (default base_link)")
    args = parser.parse_args(argv)
    if args.robot == 'husky':
        text = build_or_exit(lambda: DESCRIPTIONS['husky'](base_frame=args.base_frame))
    else:
        text = build_or_exit(DESCRIPTIONS[args.robot])
    sys.stdout.write(text + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
