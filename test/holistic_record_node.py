#!/usr/bin/env python3
"""Records H_Topic to a JSON-lines file and acknowledges each message (for test_publisher_workers.py).

Each Holistic message becomes one line (stamp, parts, present, H_Key), flushed at once, and
its header goes back on ``ack`` (std_msgs/Header), so a video-time publisher with
``sync_topics: /holistic_record/ack`` waits for this node before its first frame and loses
none. ERROR statuses on /diagnostics become lines too (``{"diagnostic": message}``).
"""

import json

import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from std_msgs.msg import Header

from sk_tracking.msg import Holistic


def main():
    rospy.init_node('holistic_record')
    out = open(rospy.get_param('~out'), 'a')
    ack = rospy.Publisher('~ack', Header, queue_size=100)

    def on_holistic(msg):
        out.write(json.dumps({'stamp': msg.header.stamp.to_sec(), 'parts': list(msg.parts),
                              'present': [bool(p) for p in msg.present], 'h_key': list(msg.H_Key)}) + '\n')
        out.flush()
        ack.publish(msg.header)

    def on_diagnostics(msg):
        for status in msg.status:
            if status.level == DiagnosticStatus.ERROR:
                out.write(json.dumps({'diagnostic': status.message}) + '\n')
                out.flush()

    rospy.Subscriber('H_Topic', Holistic, on_holistic, queue_size=100)
    rospy.Subscriber('/diagnostics', DiagnosticArray, on_diagnostics, queue_size=10)
    rospy.spin()
    out.close()


if __name__ == '__main__':
    main()
