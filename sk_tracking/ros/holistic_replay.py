"""The holistic publisher on a bag of Holistic messages: the recorded messages sent on again.

No MediaPipe runs: each recorded message goes out on ``topic`` as it was recorded (its
landmarks, parts, size, Name and frame_id), stamped with its recorded time in video time
(sk_tracking.ros.video_replay: /clock and the per-frame lockstep, as for a video) or with
the current time otherwise (paced at the recorded rate when ``realtime``). At the end, as
for any source: one all-absent message, and the node exits 0.
"""

import time

import rospy

from sk_tracking.ros.perception_node import HolisticOutputs


class HolisticRepublisher:
    """Plays a :class:`sk_tracking.ros.bag_source.BagHolisticSource` on the publisher's topic.

    Args:
        config: the publisher's PublisherConfig (``topic``, ``frame_id``, ``rate_hz``).
        source: the bag source (``landmark_messages``; its ``layout`` is the parts the
            "nobody" messages carry).
        video_time: the VideoTimeConfig (enabled or not).
    """

    def __init__(self, config, source, video_time=None):
        self.config = config
        self.source = source
        self.outputs = HolisticOutputs(config, source.layout)
        self.replay = None
        if video_time is not None and video_time.enabled:
            from sk_tracking.ros.video_replay import VideoReplay
            self.replay = VideoReplay(video_time, source, config.rate_hz)
        self.frames = 0

    def _publish_nobody(self, stamp_s=None):
        self.outputs.publish_nobody(rospy.Time.now() if stamp_s is None else rospy.Time.from_sec(stamp_s))

    def spin(self):
        """Sends every recorded message (until shutdown), then the closing "nobody"."""
        rospy.loginfo('re-publishing the recorded Holistic messages of %s on %s (%d messages, %d left out as '
                      'not later than the one before)', self.source.description,
                      rospy.resolve_name(self.config.topic), self.source.n_frames, self.source.skipped)
        if self.replay is not None:
            self.replay.start(self._publish_nobody)
        ended = False
        try:
            while not rospy.is_shutdown():
                frame = self.source.read()
                if frame is None:
                    ended = True
                    break
                if self.replay is not None:
                    self.replay.before_process(frame)
                    stamp_s = self.replay.stamp_s(frame)
                    self.outputs.republish(frame.message, rospy.Time.from_sec(stamp_s))
                    self.replay.acknowledged(stamp_s)
                else:
                    self.outputs.republish(frame.message, rospy.Time.now())
                self.frames += 1
        finally:
            self.source.close()
        if ended:
            rospy.loginfo('%s ended after %d messages; publishing "nobody" and exiting',
                          self.source.description, self.frames)
            if self.replay is not None:
                self.replay.finish(self.frames, self._publish_nobody)
            else:
                self._publish_nobody()
            time.sleep(0.3)  # let the last message leave (wall time: /clock no longer moves)
