"""Robot descriptions (URDF text) for ``robot_state_publisher`` and RViz, read at run time.

The simulator's Husky and xarm6 come from pybullet_data's URDFs, which are written for
PyBullet: their mesh paths are relative to the URDF's folder (``meshes/wheel.stl``) or
name a ROS package nobody has installed (``package://xarm_description/...``), the Husky's
still holds an unexpanded xacro ``$(optenv ...)``, its tree starts at ``base_footprint``
(REP 105 wants ``odom -> base_link`` from the simulator, so base_link must be the root),
the xarm6's starts at a ``world`` link, and both root links have an ``<inertial>``, which
KDL (robot_state_publisher) warns about. These functions read the URDF from the
installed pybullet wheel (never a copy in this repository), fix those points, and return
the text; nothing is written to disk.

Mesh filenames become absolute ``file://`` paths of the installed pybullet_data, so RViz
finds the meshes without a ROS package for them; the paths are worked out each time the
description is made, so a moved venv or an install space still works.
"""

import os
import pathlib
import re
import xml.etree.ElementTree as ET

import pybullet_data

from sk_tracking.core.errors import ConfigurationError

HUSKY_URDF = os.path.join('husky', 'husky.urdf')
XARM6_URDF = os.path.join('xarm', 'xarm6_robot.urdf')
#: husky.urdf's wheel joints (continuous), per side, and in the order joint states list them.
LEFT_WHEELS = ('front_left_wheel', 'rear_left_wheel')
RIGHT_WHEELS = ('front_right_wheel', 'rear_right_wheel')
WHEEL_JOINTS = LEFT_WHEELS + RIGHT_WHEELS

# xacro's $(optenv NAME default...): the default, as xacro gives with NAME unset.
_OPTENV = re.compile(r'\$\(optenv\s+\S+\s*([^)]*)\)')


class DescriptionError(ConfigurationError):
    """A URDF that cannot be read or turned into a description (the message names the file)."""


def data_path():
    """The folder of the installed pybullet_data (where the URDFs and meshes are)."""
    return pybullet_data.getDataPath()


def _read(relative, root=None):
    path = os.path.join(root or data_path(), relative)
    try:
        with open(path, encoding='utf-8') as f:
            text = f.read()
    except OSError as exc:
        raise DescriptionError('cannot read the URDF %s: %s' % (path, exc.strerror)) from exc
    try:
        return path, ET.fromstring(_OPTENV.sub(lambda m: m.group(1).strip(), text))
    except ET.ParseError as exc:
        raise DescriptionError('%s is not valid XML: %s' % (path, exc)) from exc


def _absolute_meshes(robot, urdf_path):
    """Rewrites every mesh filename to a file:// URI of an existing file beside the URDF."""
    folder = os.path.dirname(os.path.abspath(urdf_path))
    for mesh in robot.iter('mesh'):
        name = mesh.get('filename', '')
        if name.startswith('file://'):
            continue
        relative = name[len('package://'):] if name.startswith('package://') else name
        path = os.path.normpath(os.path.join(folder, relative))
        if not os.path.isfile(path):
            raise DescriptionError('%s: mesh %s not found (looked for %s)' % (urdf_path, name, path))
        mesh.set('filename', pathlib.Path(path).as_uri())


def _joint_between(robot, parent, child):
    for joint in robot.findall('joint'):
        if joint.find('parent').get('link') == parent and joint.find('child').get('link') == child:
            return joint
    return None


def _links(robot):
    return {link.get('name'): link for link in robot.findall('link')}


def _rename_link(robot, old, new):
    if old == new:
        return
    if new in _links(robot):
        raise DescriptionError('cannot name the root link %r: the robot already has a link of that name' % new)
    for element in list(robot.findall('link')) + [e for j in robot.findall('joint') for e in j]:
        if element.tag == 'link' and element.get('name') == old:
            element.set('name', new)
        elif element.tag in ('parent', 'child') and element.get('link') == old:
            element.set('link', new)
    for gazebo in robot.findall('gazebo'):
        if gazebo.get('reference') == old:
            gazebo.set('reference', new)


def _without_root_inertia(robot):
    """Drops the root link's <inertial>: KDL (robot_state_publisher) cannot use one there and
    warns; the physics reads the masses from the original file, not from this text."""
    link = _links(robot)[root_link(robot)]
    for inertial in link.findall('inertial'):
        link.remove(inertial)


def root_link(robot):
    """The one link that is no joint's child (raises DescriptionError if not exactly one)."""
    children = {j.find('child').get('link') for j in robot.findall('joint')}
    roots = [name for name in _links(robot) if name not in children]
    if len(roots) != 1:
        raise DescriptionError('a URDF tree needs one root link, found %s' % (roots or 'none'))
    return roots[0]


def husky_description(base_frame='base_link', root=None):
    """The Husky's URDF with ``base_link`` (renamed ``base_frame``) as its root.

    husky.urdf hangs base_link 0.14493 m above base_footprint (a fixed joint). Here the
    joint is turned round: base_footprint becomes base_link's child, 0.14493 m below it,
    so the simulator's ``odom -> base_link`` and robot_state_publisher's fixed joints
    make one tree. The wheel joints keep their names (WHEEL_JOINTS).

    Args:
        base_frame: the name of the root link (the simulator's ``base_frame``).
        root: pybullet_data's folder (default: the installed one).

    Raises:
        DescriptionError: the URDF is missing, malformed or not shaped as expected.
    """
    path, robot = _read(HUSKY_URDF, root)
    joint = _joint_between(robot, 'base_footprint', 'base_link')
    if joint is None:
        raise DescriptionError('%s: no fixed joint base_footprint -> base_link to turn round' % path)
    origin = joint.find('origin')
    xyz = [float(v) for v in origin.get('xyz', '0 0 0').split()]
    if any(float(v) != 0.0 for v in origin.get('rpy', '0 0 0').split()):
        raise DescriptionError('%s: joint %s is rotated; only a translation is turned round'
                               % (path, joint.get('name')))
    joint.find('parent').set('link', 'base_link')
    joint.find('child').set('link', 'base_footprint')
    origin.set('xyz', ' '.join(repr(-v + 0.0) for v in xyz))
    joint.set('name', 'base_footprint_joint')
    _rename_link(robot, 'base_link', base_frame)
    _absolute_meshes(robot, path)
    _without_root_inertia(robot)
    found = {j.get('name') for j in robot.findall('joint')}
    missing = [n for n in WHEEL_JOINTS if n not in found]
    if missing:
        raise DescriptionError('%s: no wheel joint(s) %s' % (path, ', '.join(missing)))
    return ET.tostring(robot, encoding='unicode')


def xarm6_description(root=None):
    """The xarm6's URDF rooted at ``link_base`` (pybullet_data's ``world`` link dropped).

    The simulator fixes the arm in the world and publishes where ``link_base`` is in its
    odometry frame (a static transform), so the arm needs no ``world`` frame of its own.

    Raises:
        DescriptionError: the URDF is missing, malformed or not shaped as expected.
    """
    path, robot = _read(XARM6_URDF, root)
    joint = _joint_between(robot, 'world', 'link_base')
    if joint is None:
        raise DescriptionError('%s: no joint world -> link_base' % path)
    robot.remove(joint)
    robot.remove(_links(robot)['world'])
    _absolute_meshes(robot, path)
    _without_root_inertia(robot)
    return ET.tostring(robot, encoding='unicode')


#: What ``robot_description.py`` can print, by name.
DESCRIPTIONS = {'husky': husky_description, 'xarm6': xarm6_description}
