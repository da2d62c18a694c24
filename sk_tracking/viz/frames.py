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

from sk_tracking.core.params import ParameterError, Params

StaticFrame = collections.namedtuple('StaticFrame', ['parent_frame', 'child_frame', 'x', 'y', 'z',
                                                     'roll_deg', 'pitch_deg', 'yaw_deg'])

#: Positions beyond this many metres from the parent are a typo, not a camera placement.
MAX_OFFSET_M = 1000.0


def quaternion_from_rpy(roll_rad, pitch_rad, yaw_rad):
    """(x, y, z, w) of the rotation Rz(yaw) * Ry(pitch) * Rx(roll): roll first, about fixed axes."""
    cr, sr = math.cos(roll_rad / 2), math.sin(roll_rad / 2)
    cp, sp = math.cos(pitch_rad / 2), math.sin(pitch_rad / 2)
    cy, sy = math.cos(yaw_rad / 2), math.sin(yaw_rad / 2)
    return (sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def frame_id(params, name, default):
    """A TF frame id: non-empty, no spaces, no leading '/' (tf2 refuses those)."""
    return params.frame_id(name, default)


def static_frame_config(lookup):
    """The ``static_frame`` node's parameters.

    Args:
        lookup: callable name -> value or MISSING.

    Returns:
        StaticFrame: ``parent_frame`` (default odom), ``child_frame`` (camera), ``x``, ``y``,
        ``z`` (metres, default 0, at most 1000 from the parent), ``roll_deg``,
        ``pitch_deg``, ``yaw_deg`` (degrees, default 0, within +-360).

    Raises:
        ParameterError: naming the first bad parameter, or both frames when they are the same.
    """
    params = Params(lookup)
    config = StaticFrame(
        parent_frame=frame_id(params, 'parent_frame', 'odom'),
        child_frame=frame_id(params, 'child_frame', 'camera'),
        x=params.number('x', 0.0, -MAX_OFFSET_M, MAX_OFFSET_M),
        y=params.number('y', 0.0, -MAX_OFFSET_M, MAX_OFFSET_M),
        z=params.number('z', 0.0, -MAX_OFFSET_M, MAX_OFFSET_M),
        roll_deg=params.number('roll_deg', 0.0, -360.0, 360.0),
        pitch_deg=params.number('pitch_deg', 0.0, -360.0, 360.0),
        yaw_deg=params.number('yaw_deg', 0.0, -360.0, 360.0),
    )
    if config.parent_frame == config.child_frame:
        raise ParameterError('parameters parent_frame and child_frame must differ, both are %r' % config.parent_frame)
    return config


def frame_quaternion(config):
    """The quaternion (x, y, z, w) of a :class:`StaticFrame`'s rotation."""
    return quaternion_from_rpy(*(math.radians(a) for a in (config.roll_deg, config.pitch_deg, config.yaw_deg)))
