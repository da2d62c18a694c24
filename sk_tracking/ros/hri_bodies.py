"""REP 155 (ROS4HRI) body topics of the operator publisher.

Per camera frame, under ``bodies_ns`` (default ``humans/bodies``, relative: ``/humans/bodies``
in the root namespace):

- ``<ns>/tracked``: the ids of every tracked body (``IdsList``: header + ``string[] ids``),
  visible or briefly out of view;
- ``<ns>/<id>/roi``: ``sensor_msgs/RegionOfInterest``, the body's region in pixels of the
  full image, for each body detected in this frame;
- ``<ns>/<id>/skeleton2d``: ``Skeleton2D`` (18 normalised keypoints, COCO order) for each
  body whose landmarks MediaPipe found in this frame (the operator, or while nobody holds
  control the candidate whose crop was checked: one a frame, in turn).

The TF frame ``body_<id>`` is :class:`sk_tracking.ros.people_viz.PeopleViz`'s. The list
and skeleton types are ``hri_msgs``' when that package is importable, else sk_tracking's
own messages of the same shape (:data:`MSG_PACKAGE` says which). Per-body publishers are
created when a body appears and unregistered once it has been gone
``body_topics_timeout_s`` (:class:`sk_tracking.people.hri.BodyTopicBook`): bounded however
many people come and go. Called from one thread (the node's perception loop).
"""

import rospy
from sensor_msgs.msg import RegionOfInterest
from std_msgs.msg import Header

from sk_tracking.people.hri import BodyTopicBook, coco18, pixel_roi

try:  # REP 155's own messages where installed (not packaged in Debian bookworm)
    from hri_msgs.msg import IdsList, NormalizedPointOfInterest2D, Skeleton2D
    MSG_PACKAGE = 'hri_msgs'
except ImportError:
    from sk_tracking.msg import IdsList, NormalizedPointOfInterest2D, Skeleton2D
    MSG_PACKAGE = 'sk_tracking'


def roi_message(box, width, height):
    """A sensor_msgs/RegionOfInterest of ``box`` (pixels) clipped to the image."""
    x, y, w, h = pixel_roi(box, width, height)
    return RegionOfInterest(x_offset=x, y_offset=y, width=w, height=h, do_rectify=False)


def skeleton_message(pose, header):
    """A Skeleton2D of full-frame MediaPipe pose landmarks ((33, 4))."""
    return Skeleton2D(header=header, skeleton=[NormalizedPointOfInterest2D(x=float(x), y=float(y), c=float(c))
                                               for x, y, c in coco18(pose)])


class BodiesPublisher:
    """Publishes the REP 155 body topics (see the module docstring).

    Args:
        config: :class:`sk_tracking.people.hri.HriConfig`.
    """

    def __init__(self, config):
        self.ns = config.bodies_ns
        self.book = BodyTopicBook(config.forget_after_s, config.max_bodies)
        self.tracked_pub = rospy.Publisher(self.ns + '/tracked', IdsList, queue_size=10)
        self._pubs = {}  # id -> (roi publisher, skeleton2d publisher)

    @property
    def body_ids(self):
        """Ids that have their own publishers now, sorted."""
        return sorted(self._pubs)

    def publish(self, state, header, width, height, now_s):
        """Publishes one frame's bodies.

        Args:
            state: the operator tracker's :class:`sk_tracking.people.operator_tracking.FrameState`.
            header: std_msgs/Header of the frame (stamp, camera frame).
            width, height: the full image's size in pixels.
            now_s: the tracker's clock (frame stamps in video time), for the bookkeeping.
        """
        ids = [p.id for p in state.people]
        change = self.book.update(ids, now_s)
        for body_id in change.removed:
            self._remove(body_id)
        for body_id in change.added:
            self._pubs[body_id] = (
                rospy.Publisher('%s/%s/roi' % (self.ns, body_id), RegionOfInterest, queue_size=5),
                rospy.Publisher('%s/%s/skeleton2d' % (self.ns, body_id), Skeleton2D, queue_size=5))
        self.tracked_pub.publish(IdsList(header=header, ids=ids))
        for person in state.people:
            pubs = self._pubs.get(person.id)
            if pubs is None or not person.visible:
                continue
            pubs[0].publish(roi_message(person.body, width, height))
            pose = state.poses.get(person.id)
            if pose is not None:
                pubs[1].publish(skeleton_message(pose, header))

    def end(self, stamp, frame_id):
        """The source ended: an empty list, and every per-body publisher unregistered."""
        self.tracked_pub.publish(IdsList(header=Header(stamp=stamp, frame_id=frame_id), ids=[]))
        for body_id in self.book.clear():
            self._remove(body_id)

    def _remove(self, body_id):
        for pub in self._pubs.pop(body_id, ()):
            pub.unregister()
