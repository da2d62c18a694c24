#!/usr/bin/env python3
"""The CSV logger: appends every labelled Holistic message on ``H_Topic`` to a project CSV.

One row per message with a non-empty ``Name``; unlabelled frames, frames missing a
``required_parts`` part, frames of another layout than the file's and frames whose class
``record`` and ``train`` would refuse (``sk_tracking.data.class_names.class_name_problem``,
logged with the reason) are skipped and counted. The project files are checked before
subscribing: a project name too long for a file, a folder or a symlink out of the data directory in their place (unless
``allow_outside_data_dir`` is true), or a data directory that is a file ends the node
with exit code 2 and one line naming the parameter. The file is created (or checked,
when it exists) with the first message's layout; an existing file of another layout is
refused, untouched, and the node ends with exit code 1 (so does a file that cannot be
created). Rows are buffered and flushed every ``flush_period_s`` (at most 1 s, so a
SIGKILL loses at most a second of rows) and on shutdown:
SIGINT and SIGTERM both end the node after every received row is written. When rows
cannot be written (disk full), the file is cut back to its last whole row, the error is
logged once and the node ends with exit code 1.
A bad parameter ends the node with exit code 2.
"""

import signal
import sys
import threading

import rospy

from sk_tracking.core.paths import PathError, make_parent
from sk_tracking.data.dataset_writer import DatasetWriter
from sk_tracking.data.logger_config import logger_config
from sk_tracking.data.project import DatasetError, WriteFailedError
from sk_tracking.msg import Holistic
from sk_tracking.perception.layout import LayoutError
from sk_tracking.ros.convert import HolisticReader
from sk_tracking.ros.launch_end import EndAfterProcess
from sk_tracking.ros.params import build_or_exit, init_node, private_lookup

TOPIC = 'H_Topic'


class ListenerNode:
    """Owns the subscription and the writer; the lock serialises callback, timer and close."""

    def __init__(self, config):
        self.config = config
        self.csv_path = config.csv_path
        self.source_name = config.source_name or rospy.resolve_name(TOPIC)
        self.reader = HolisticReader(config.required_parts)
        self.lock = threading.Lock()
        self.writer = None
        self.failed = False
        make_parent(self.csv_path)  # PathError (exit 1) before subscribing when it cannot be made
        # No queue limit: a burst of messages is written, not dropped (a row takes ~20 us).
        self.sub = rospy.Subscriber(TOPIC, Holistic, self._on_message, queue_size=None)
        self.timer = rospy.Timer(rospy.Duration(min(config.flush_period_s, 1.0)), self._on_timer)
        rospy.loginfo('logging labelled %s to %s (required parts: %s, flush every %.2f s)',
                      rospy.resolve_name(TOPIC), self.csv_path,
                      ','.join(config.required_parts) or 'none', config.flush_period_s)

    def _on_message(self, msg):
        got = self.reader.read_or_warn(msg, TOPIC)
        if got is None:
            return
        layout, _ = got
        with self.lock:
            if self.failed:
                return
            if self.writer is None:
                if not msg.Name:
                    return  # no file for a session that never labels a frame
                try:
                    self.writer = DatasetWriter(self.csv_path, layout, self.source_name,
                                                self.config.required_parts, self.config.flush_period_s,
                                                json_path=self.config.json_path)
                except (DatasetError, LayoutError, PathError, OSError) as exc:
                    # One fatal line and the end, never a traceback per message.
                    self.failed = True
                    rospy.logfatal('%s: %s', rospy.get_name(), exc)
                    rospy.signal_shutdown('refused project file')
                    return
                rospy.loginfo('writing %s rows to %s from row %d', layout.describe(),
                              self.csv_path, self.writer.first_row)
                if self.writer.repaired:
                    rospy.logwarn('%s', self.writer.repaired)
            try:
                written = self.writer.write(msg.Name, msg.H_Key, msg.present, layout)
            except WriteFailedError as exc:
                self._stop_on_write_error(exc)
                return
            if not written and self.writer.refused_class:
                # The same check as record, train and dataset validate: say why, not only how many.
                rospy.logwarn_throttle(10.0, 'skipping frames whose class cannot be recorded: %s'
                                       % self.writer.refused_class)
            elif not written:
                rospy.loginfo_throttle(10.0, 'skipped frames so far: %s' % self._skipped_text())
            elif self.writer.rows_written % 500 == 0:
                rospy.loginfo('%d rows written: %s', self.writer.rows_written, dict(self.writer.classes))

    def _on_timer(self, _event):
        with self.lock:
            if self.writer is not None and not self.failed:
                try:
                    self.writer.flush_if_due()
                except WriteFailedError as exc:
                    self._stop_on_write_error(exc)

    def _stop_on_write_error(self, exc):
        """Called with the lock held: one clear error, then the node ends (no retry loop)."""
        self.failed = True
        rospy.logfatal('%s: %s', rospy.get_name(), exc)
        rospy.signal_shutdown('cannot write rows')

    def _skipped_text(self):
        return ', '.join('%s %d' % kv for kv in sorted(self.writer.skipped.items())) or 'none'

    def close(self):
        """Stops receiving, then writes out everything received."""
        self.timer.shutdown()
        self.sub.unregister()
        with self.lock:
            if self.writer is None:
                rospy.loginfo('no labelled message received; nothing written')
                return
            try:
                self.writer.close()
            except WriteFailedError as exc:
                self.failed = True
                rospy.logfatal('%s: %s', rospy.get_name(), exc)
                return
            rospy.loginfo('closed %s: %d rows this session %s; skipped: %s', self.csv_path,
                          self.writer.rows_written, dict(self.writer.classes), self._skipped_text())


def main():
    # rospy's own handlers are replaced by ours so both signals take the same path:
    # request shutdown, leave spin(), then close() flushes every received row.
    init_node('listener', disable_signals=True)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda signum, _frame: rospy.signal_shutdown(signal.Signals(signum).name))
    config = build_or_exit(lambda: logger_config(private_lookup))
    try:
        node = ListenerNode(config)
    except PathError as exc:
        rospy.logfatal('%s: %s', rospy.get_name(), exc)
        return 1
    # record.launch: the publisher's exit (its schedule done) ends the launch, without
    # roslaunch's REQUIRED-process banner; this node's shutdown then writes every row.
    if config.end_launch_after:
        EndAfterProcess(config.end_launch_after)
    rospy.spin()
    node.close()
    return 1 if node.failed else 0


if __name__ == '__main__':
    sys.exit(main())
