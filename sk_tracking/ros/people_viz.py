"""People in RViz: each person's skeleton as markers, and a TF frame ``body_<id>`` per person.

The geometry is :mod:`sk_tracking.perception.skeleton`'s (metric skeletons placed in the
camera frame); this module only turns it into messages:

- on ``marker_topic`` (default ``skeleton``, relative), a visualization_msgs/MarkerArray in
  the frame of the Holistic message (the input image's frame, or the ``frame_id``
  parameter): per person the namespace ``body_<id>`` with marker 0, a LINE_LIST of the
  bones (pose connections and both hands, hung from the pose's wrists), and marker 1, a
  SPHERE_LIST of the joints. Markers carry ``marker_lifetime_s`` (0: forever), a person
  who is no longer found gets a DELETE of both markers, and the end of the source a
  DELETEALL, so no stale skeleton stays on screen;
- on /tf, ``<camera frame> -> body_<id>`` midway between the hips (ROS4HRI's body frame,
  REP 103 axes about the person: x where they face, y their left, z up), sent only for
  frames in which the person's pose is found.
"""

import rospy
import tf2_ros
from geometry_msgs.msg import Point, TransformStamped
from std_msgs.msg import ColorRGBA, Header
from visualization_msgs.msg import Marker, MarkerArray

from sk_tracking.perception.drawing import PART_COLOURS, connections
from sk_tracking.perception.skeleton import SkeletonBuilder, quaternion_xyzw, resolve_convention

BONES_ID = 0
JOINTS_ID = 1
#: Line width of the bones and diameter of the joints, metres.
BONE_WIDTH_M = 0.02
JOINT_DIAMETER_M = 0.04


def body_frame(body_id):
    """The ROS4HRI frame name of a body: ``body_<id>``."""
    return 'body_' + body_id


def part_colour(part):
    """The part's colour as on the annotated image (drawing.PART_COLOURS is BGR, 0..255)."""
    b, g, r = PART_COLOURS.get(part, (200, 200, 200))
    return ColorRGBA(r / 255.0, g / 255.0, b / 255.0, 1.0)


def skeleton_markers(body_id, skeleton, header, lifetime_s):
    """The bones (LINE_LIST) and joints (SPHERE_LIST) markers of one person.

    Args:
        body_id: the person's id (namespace ``body_<id>``).
        skeleton: a :class:`sk_tracking.perception.skeleton.PersonSkeleton`.
        header: std_msgs/Header (the frame and stamp of the points).
        lifetime_s: seconds the markers stay without an update, 0 for ever.
    """
    lifetime = rospy.Duration(lifetime_s)
    bones = Marker(header=header, ns=body_frame(body_id), id=BONES_ID, type=Marker.LINE_LIST,
                   action=Marker.ADD, lifetime=lifetime)
    joints = Marker(header=header, ns=body_frame(body_id), id=JOINTS_ID, type=Marker.SPHERE_LIST,
                    action=Marker.ADD, lifetime=lifetime)
    for marker in (bones, joints):
        marker.pose.orientation.w = 1.0
    bones.scale.x = BONE_WIDTH_M
    joints.scale.x = joints.scale.y = joints.scale.z = JOINT_DIAMETER_M
    for part, points in skeleton.points.items():
        colour = part_colour(part)
        shown = skeleton.visible[part]
        for a, b in connections(part):
            if shown[a] and shown[b]:
                bones.points.extend([Point(*points[a]), Point(*points[b])])
                bones.colors.extend([colour, colour])
        for point, ok in zip(points, shown):
            if ok:
                joints.points.append(Point(*point))
                joints.colors.append(colour)
    return [bones, joints]


def delete_markers(body_id, header):
    """DELETE of both markers of a person."""
    return [Marker(header=header, ns=body_frame(body_id), id=i, action=Marker.DELETE) for i in (BONES_ID, JOINTS_ID)]


def body_transform(body_id, skeleton, header):
    """The TransformStamped ``header.frame_id -> body_<id>`` at the person's hips."""
    t = TransformStamped(header=header, child_frame_id=body_frame(body_id))
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = (float(v) for v in
                                                                                       skeleton.root)
    q = quaternion_xyzw(skeleton.rotation)
    t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = (float(v)
                                                                                                      for v in q)
    return t


class PeopleViz:
    """Publishes the people of each frame as markers and TF (see the module docstring).

    Called from one thread (the node's perception loop).

    Args:
        config: :class:`sk_tracking.perception.skeleton_config.SkeletonConfig`.
        mirrored: the images are mirrored selfie views.
    """

    def __init__(self, config, mirrored=False):
        self.config = config
        self.mirrored = mirrored
        self._builders = {}
        self._shown = set()
        self.marker_pub = (rospy.Publisher(config.marker_topic, MarkerArray, queue_size=5)
                           if config.publish_markers else None)
        self.tf = tf2_ros.TransformBroadcaster() if config.publish_tf else None

    def _builder(self, frame_id):
        convention = resolve_convention(self.config.camera_convention, frame_id)
        if convention not in self._builders:
            self._builders[convention] = SkeletonBuilder(self.config.horizontal_fov_deg, convention, self.mirrored)
        return self._builders[convention]

    def publish(self, stamp, frame_id, people, camera=None):
        """Shows the people of one frame; those shown before and missing now are deleted.

        Args:
            stamp: rospy.Time of the frame.
            frame_id: the camera frame (the Holistic message's).
            people: dict body id -> perception Detection (its absent parts are skipped;
                a detection that places nobody counts as the person not found).
            camera: the CameraModel of the detections' image (None: horizontal_fov_deg on it).
        """
        if self.marker_pub is None and self.tf is None:
            return
        header = Header(stamp=stamp, frame_id=frame_id)
        builder = self._builder(frame_id)
        markers, transforms, shown = [], [], set()
        for body_id, detection in people.items():
            skeleton = builder.build(detection, camera) if detection is not None else None
            if skeleton is None:
                continue
            shown.add(body_id)
            markers.extend(skeleton_markers(body_id, skeleton, header, self.config.marker_lifetime_s))
            if skeleton.root is not None:
                transforms.append(body_transform(body_id, skeleton, header))
        for body_id in sorted(self._shown - shown):
            markers.extend(delete_markers(body_id, header))
        self._shown = shown
        if self.tf is not None and transforms:
            self.tf.sendTransform(transforms)
        if self.marker_pub is not None and markers:
            self.marker_pub.publish(MarkerArray(markers=markers))

    def clear(self, stamp, frame_id):
        """Removes every skeleton (DELETEALL): the source ended."""
        self._shown = set()
        if self.marker_pub is not None:
            header = Header(stamp=stamp, frame_id=frame_id)
            self.marker_pub.publish(MarkerArray(markers=[Marker(header=header, action=Marker.DELETEALL)]))
