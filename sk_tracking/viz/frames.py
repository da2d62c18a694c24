"""A fixed frame placed in another: where the camera stands in the robot's world.

The perception node draws the skeleton in the frame ``camera``; a viewer whose fixed
frame is ``odom`` needs ``odom -> camera``. :func:`static_frame_config` reads that
transform from a node's parameters (position in metres, roll, pitch and yaw in degrees
about the parent's fixed x, y and z axes, applied in that order, as tf's
static_transform_publisher takes them) and :func:`quaternion_from_rpy` turns the angles
into the quaternion a geometry_msgs/Transform carries. Plain Python: no ROS.
"""

import collections
import math

from typing import Tuple

from sk_tracking.core.declarations import Declaration, Lookup, Parameter
from sk_tracking.core.params import ParameterError

StaticFrame = collections.namedtuple('StaticFrame', ['parent_frame', 'child_frame', 'x', 'y', 'z',
                                                     'roll_deg', 'pitch_deg', 'yaw_deg'])

#: Positions beyond this many metres from the parent are a typo, not a camera placement.
MAX_OFFSET_M = 1000.0


def quaternion_from_rpy(roll_rad: float, pitch_rad: float, yaw_rad: float) -> Tuple[float, float, float, float]:
    """(x, y, z, w) of the rotation Rz(yaw) * Ry(pitch) * Rx(roll): roll first, about fixed axes."""
    cr, sr = math.cos(roll_rad / 2), math.sin(roll_rad / 2)
    cp, sp = math.cos(pitch_rad / 2), math.sin(pitch_rad / 2)
    cy, sy = math.cos(yaw_rad / 2), math.sin(yaw_rad / 2)
    return (sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def _offset(name: str, doc: str) -> Parameter:
    return Parameter(name, 'number', 0.0, doc, minimum=-MAX_OFFSET_M, maximum=MAX_OFFSET_M, unit='m')


def _angle(name: str, doc: str) -> Parameter:
    return Parameter(name, 'number', 0.0, doc, minimum=-360.0, maximum=360.0, unit='deg')


#: The ``static_frame`` node's parameters.
STATIC_FRAME_PARAMETERS = Declaration('static_frame', [
    Parameter('parent_frame', 'frame_id', 'odom', 'the frame it is placed in'),
    Parameter('child_frame', 'frame_id', 'camera', 'the frame placed'),
    _offset('x', "position along the parent's x"),
    _offset('y', "position along the parent's y"),
    _offset('z', "position along the parent's z"),
    _angle('roll_deg', "rotation about the parent's x, first"),
    _angle('pitch_deg', "then about the parent's y"),
    _angle('yaw_deg', "then about the parent's z"),
], 'one fixed transform on /tf_static (the camera in the robot\'s world)')


def static_frame_config(lookup: Lookup) -> StaticFrame:
    """The ``static_frame`` node's parameters (:data:`STATIC_FRAME_PARAMETERS`).

    Args:
        lookup: callable name -> value or MISSING.

    Raises:
        ParameterError: naming the first bad parameter, or both frames when they are the same.
    """
    config = StaticFrame(**STATIC_FRAME_PARAMETERS.read(lookup))
    if config.parent_frame == config.child_frame:
        raise ParameterError('parameters parent_frame and child_frame must differ, both are %r' % config.parent_frame)
    return config


def frame_quaternion(config: StaticFrame) -> Tuple[float, float, float, float]:
    """The quaternion (x, y, z, w) of a :class:`StaticFrame`'s rotation."""
    return quaternion_from_rpy(*(math.radians(a) for a in (config.roll_deg, config.pitch_deg, config.yaw_deg)))
