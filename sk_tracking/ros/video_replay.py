"""The holistic publisher's replay in video time: a VideoClock and a Lockstep around its loop.

Per frame: ``before_process`` moves /clock to the frame's stamp (so the simulator steps
while MediaPipe runs), ``stamp_s`` waits for the clock-sync topics and gives the frame's
stamp, ``acknowledged`` waits for the sync topics. See sk_tracking.perception.video_time.

A frame's stamp is ``clock_start_s + index / fps``, except for a source with
``recorded_clock`` (a bag): its frames keep the ROS time they were recorded at, so a
replay of a recorded run is that run's /clock, frame for frame.
"""

import rospy

from sk_tracking.perception.video_time import VideoClock
from sk_tracking.ros.lockstep import Lockstep


class VideoReplay:
    """Drives one recorded source through the pipeline in video time.

    Args:
        video_time: the enabled VideoTimeConfig.
        source: the recorded source (a video, a performance or a folder).
        rate_hz: the ``rate_hz`` parameter: a folder plays at it when given; a video or a
            performance at its own rate.
    """

    def __init__(self, video_time, source, rate_hz):
        self.config = video_time
        # Still images (a folder) have no rate of their own: rate_hz gives them one.
        fps = rate_hz if rate_hz > 0 and source.still_images else source.fps
        self.clock = VideoClock(fps, video_time.clock_start_s)
        self.lockstep = Lockstep(video_time, rospy.is_shutdown)
        self.source = source
        self.recorded = bool(source.recorded_clock)
        # The start-up probes come one period before the first frame (a bag: where its
        # recorded run's came, see sk_tracking.ros.bag_source).
        self._start_s = source.start_s if self.recorded else self.clock.stamp_s(-1)
        if self.recorded:
            rospy.loginfo('video time: %s keeps its recorded times (start at %.3f s, first frame at %.3f s); '
                          'clock_start_s is not used', source.description, self._start_s, source.first_stamp_s)

    def frame_stamp_s(self, frame):
        """The ROS time of ``frame``: its recorded time, or its index on the video clock."""
        return frame.source_time_s if self.recorded else self.clock.stamp_s(frame.index)

    def start(self, publish_nobody):
        """Before the first frame: waits (with "nobody" probes) for the chain to answer."""
        rospy.loginfo('video time: every frame at %.3g frames/s of ROS time; waiting on %s',
                      self.clock.fps, ', '.join(self.config.clock_sync_topics + self.config.sync_topics) or 'nothing')
        self.lockstep.prime(self._start_s, publish_nobody, 6 * self.config.sync_timeout_s)

    def before_process(self, frame):
        self.lockstep.advance(self.frame_stamp_s(frame))

    def stamp_s(self, frame):
        """The frame's stamp, once the clock-sync topics reached it."""
        stamp_s = self.frame_stamp_s(frame)
        self.lockstep.wait_clock_sync(stamp_s)
        return stamp_s

    def acknowledged(self, stamp_s):
        """Waits until the sync topics acknowledged the frame stamped ``stamp_s``."""
        self.lockstep.wait_sync(stamp_s)

    def finish(self, frames, publish_nobody):
        """After the last of ``frames`` frames: the closing "nobody", acknowledged, one period on."""
        if self.recorded:
            end_s = self.source.end_s
        else:
            end_s = self.clock.stamp_s(frames)
        self.lockstep.advance(end_s)
        publish_nobody(end_s)
        self.lockstep.wait_sync(end_s)
        rospy.loginfo('video time: %d frames in lockstep; acknowledgement timeouts: %s',
                      frames, self.lockstep.stats() or 'none')
