#!/usr/bin/env python3
"""The trainer node: trains the four pipelines on a dataset CSV, saves the best bundle, exits.

A launch-file wrapper around ``python -m sk_tracking train`` (see
``sk_tracking.learning.trainer_config`` for the parameters). It logs the accuracy table
and the chosen model, and ends with exit code 0; a bad parameter (an output path outside the data directory
included) ends it with code 2 before any training, a dataset, training or write failure
with code 1, leaving no new file behind.
"""

import sys

import rospy

from sk_tracking.core.params import ParameterError
from sk_tracking.core.paths import PathError
from sk_tracking.data.project import DatasetError
from sk_tracking.learning.algorithms import TrainingError
from sk_tracking.learning.bundle import BundleError
from sk_tracking.learning.trainer import train_to_bundle
from sk_tracking.learning.trainer_config import TRAINER_PARAMETERS, trainer_config
from sk_tracking.ros.launch_end import end_launch
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup


def main():
    init_node('trainer')
    try:
        train()
    finally:
        # train.launch: training over (done, failed or refused) ends the launch as Ctrl-C
        # would, instead of a required node whose exit roslaunch reports as a death.
        if ends_launch():
            end_launch('training over')


def ends_launch():
    """The declared ``end_launch`` flag; false when it is not one (the node has said so already)."""
    try:
        return TRAINER_PARAMETERS['end_launch'].read(private_lookup)
    except ParameterError:
        return False


def train():
    config = build_or_exit(lambda: trainer_config(private_lookup))
    rospy.loginfo('training on %s', config.csv)
    try:
        run = train_to_bundle(config.csv, config.data_dir, out=config.out, parts=config.parts,
                              report_json=config.report_json, confusion_png=config.confusion_png,
                              allow_outside=config.allow_outside_data_dir, algorithms=config.algorithms,
                              features=config.features, test_size=config.test_size,
                              random_state=config.random_state, split=config.split,
                              cv_folds=config.cv_folds, drop_empty=config.drop_empty, replace=config.replace,
                              selection=config.selection, progress=False)
    except (DatasetError, TrainingError, BundleError, PathError) as exc:
        rospy.logfatal('%s: %s', rospy.get_name(), exc)
        sys.exit(1)
    if run.dropped_empty:
        rospy.loginfo('dropped %d rows in which nobody was found (drop_empty)', run.dropped_empty)
    rospy.loginfo('\n%s\n%s', run.result.table(), run.result.per_class_table())
    rospy.loginfo('chosen %s; bundle %s; confusion matrix %s%s', run.result.chosen, run.bundle_path,
                  run.confusion_png, '; report %s' % run.report_json if run.report_json else '')


if __name__ == '__main__':
    main()
