"""Where a performance should take the base: the ideal path of robot control's actions.

A performance (:mod:`sk_tracking.perception.performance`) lists segments, each showing
one class for a while. :func:`plan_path` drives an ideal base through them: each
segment's class mapped to its action, the action to a velocity as robot control maps it
(:data:`sk_tracking.control.robot_control.MOTION_ACTIONS`), held for the segment's whole
length. The demo monitor sets that plan beside the driven path; its parameters
(:data:`PLAN_PARAMETERS`) are read by :func:`planned_path_config`. No ROS.
"""

import collections
import math
from typing import Callable, List, Optional

from sk_tracking.control.robot_config import NO_FILE, load_robot_config
from sk_tracking.control.robot_control import MOTION_ACTIONS
from sk_tracking.core.actions import ActionMap, ActionMapError
from sk_tracking.core.declarations import Declaration, Lookup, Parameter
from sk_tracking.core.params import MISSING, ParameterError
from sk_tracking.perception.performance import Performance, PerformanceError, load_performance

PlannedSegment = collections.namedtuple('PlannedSegment', [
    'name', 'label', 'action', 'start_s', 'end_s', 'distance_m', 'heading_deg', 'end_pose'])
PlannedSegment.__doc__ = """Where one segment should take the base.

Attributes:
    name, label: the segment's.
    action: the mapped action ('' for none).
    start_s, end_s: its time span in the performance, s.
    distance_m: path length it should drive (>= 0).
    heading_deg: heading change it should make (counter-clockwise positive).
    end_pose: (x_m, y_m, yaw_rad) at its end, from the start pose (0, 0, 0).
"""

#: The robot's speeds the plan drives at: ``robot/NAME`` set on the node, else ``NAME`` of
#: the ``robot_config`` file (read strictly, as robot control reads it).
ROBOT_PREFIX = 'robot/'


def plan_path(performance: Performance, action_of: Callable[[str], str], linear_speed_mps: float,
              angular_speed_radps: float) -> List[PlannedSegment]:
    """The path of an ideal base that does each segment's action for the segment's whole length.

    Ideal: no acceleration ramp, no detection delay, no smoothing; the driven path lags it
    by a few frames at every change.

    Args:
        performance: a :class:`sk_tracking.perception.performance.Performance`.
        action_of: callable class name -> action ('' or anything not in
            :data:`MOTION_ACTIONS` stops).
        linear_speed_mps: speed of GO and BACK.
        angular_speed_radps: yaw rate of LEFT and RIGHT.

    Returns:
        A list of :class:`PlannedSegment`.
    """
    x = y = yaw = 0.0
    out = []
    for s in performance.segments:
        action = action_of(s.label) if s.label else ''
        lin, ang = MOTION_ACTIONS.get(action, (0, 0))
        duration_s = s.n_frames / performance.fps
        v, w = lin * linear_speed_mps, ang * angular_speed_radps
        if w:
            yaw += w * duration_s
        else:
            x += v * duration_s * math.cos(yaw)
            y += v * duration_s * math.sin(yaw)
        out.append(PlannedSegment(s.name, s.label, action, s.start_s, s.start_s + duration_s,
                                  abs(v) * duration_s, math.degrees(w * duration_s), (x, y, yaw)))
    return out


#: The parameters of a planned path (the demo monitor's).
PLAN_PARAMETERS = Declaration('planned_path', [
    Parameter('performance', 'text', '', 'a performance file: its planned path goes beside the driven one ("": none)'),
    Parameter('actions', 'text', '', 'the action map that turns its classes into actions'),
    Parameter('robot_config', 'text', '', 'a robot YAML whose speeds the plan drives at ("" or none: no file)'),
    Parameter(ROBOT_PREFIX + 'linear_speed_mps', 'number', 0.1, 'GO/BACK speed of the plan (over the file\'s)',
              minimum=0.0, unit='m/s'),
    Parameter(ROBOT_PREFIX + 'angular_speed_radps', 'number', 0.1,
              'LEFT/RIGHT turn rate of the plan (over the file\'s)', minimum=0.0, unit='rad/s'),
])


def _robot_lookup(lookup: Lookup) -> Lookup:
    """``lookup`` with ``robot/NAME`` answered by the ``robot_config`` file's ``NAME`` when unset."""
    path = lookup('robot_config')
    if path is MISSING or str(path).strip() in NO_FILE:
        return lookup
    file_values = load_robot_config(str(path))

    def robot(name: str) -> object:
        value = lookup(name)
        if value is MISSING and name.startswith(ROBOT_PREFIX):
            return file_values.get(name[len(ROBOT_PREFIX):], MISSING)
        return value
    return robot


def planned_path_config(lookup: Lookup) -> Optional[List[PlannedSegment]]:
    """The planned path of the ``performance`` parameter's file, or None when it is not set.

    Args:
        lookup: callable name -> value or MISSING (the node's private parameters).

    Raises:
        ParameterError: naming the parameter: a performance or action map that cannot be
            read, a robot config that cannot (``robot_config``), a bad speed.
    """
    if not PLAN_PARAMETERS.read(lookup, ['performance']).performance:
        return None  # nothing planned: the robot config is not read either
    v = PLAN_PARAMETERS.read(_robot_lookup(lookup))
    try:
        performance = load_performance(v.performance)
        actions = ActionMap.from_yaml(v.actions)
    except PerformanceError as exc:
        raise ParameterError('parameter performance: %s' % exc) from None
    except ActionMapError as exc:
        raise ParameterError('parameter actions: %s' % exc) from None

    def action_of(label: str) -> str:
        try:
            return actions.entry(label)[0]
        except KeyError:
            return ''
    return plan_path(performance, action_of, v[ROBOT_PREFIX + 'linear_speed_mps'],
                     v[ROBOT_PREFIX + 'angular_speed_radps'])
