"""Robot descriptions for robot_state_publisher: pybullet_data's Husky and xarm6 made usable
at run time (root links, file:// meshes, no xacro left), and the pan-tilt URDF written here."""

import os
import shutil
import subprocess
import sys
import urllib.parse
import xml.etree.ElementTree as ET

import pytest

from sk_tracking.sim.description import (DescriptionError, WHEEL_JOINTS, data_path, husky_description,
                                         root_link, xarm6_description)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PAN_TILT_URDF = os.path.join(ROOT, 'urdf', 'pan_tilt.urdf')
XARM6_JOINTS = ('joint1', 'joint2', 'joint3', 'joint4', 'joint5', 'joint6')


def joints(robot):
    return {j.get('name'): j for j in robot.findall('joint')}


def parent_of(robot, link):
    return next(j.find('parent').get('link') for j in robot.findall('joint') if j.find('child').get('link') == link)


def assert_meshes_are_existing_files(robot):
    meshes = [m.get('filename') for m in robot.iter('mesh')]
    assert meshes
    for name in meshes:
        assert name.startswith('file:///'), name
        assert os.path.isfile(urllib.parse.unquote(name[len('file://'):])), name


def test_husky_has_base_link_as_root_and_base_footprint_below_it():
    robot = ET.fromstring(husky_description())
    assert root_link(robot) == 'base_link'
    joint = joints(robot)['base_footprint_joint']
    assert (joint.find('parent').get('link'), joint.find('child').get('link')) == ('base_link', 'base_footprint')
    assert [float(v) for v in joint.find('origin').get('xyz').split()] == [0.0, 0.0, -0.14493]
    assert 'chassis_joint' not in joints(robot)


def test_husky_wheels_are_continuous_joints_on_base_link():
    robot = ET.fromstring(husky_description())
    for name in WHEEL_JOINTS:
        joint = joints(robot)[name]
        assert joint.get('type') == 'continuous'
        assert joint.find('parent').get('link') == 'base_link'
    assert parent_of(robot, 'front_left_wheel_link') == 'base_link'


def test_husky_meshes_are_absolute_file_uris_and_no_xacro_is_left():
    text = husky_description()
    assert '$(' not in text  # husky.urdf's imu_joint had $(optenv HUSKY_IMU_RPY ...)
    robot = ET.fromstring(text)
    assert_meshes_are_existing_files(robot)
    imu = joints(robot)['imu_joint'].find('origin')
    assert (imu.get('rpy'), imu.get('xyz')) == ('0 -1.5708 3.1416', '0.19 0 0.149')  # xacro's defaults


def test_the_root_links_carry_no_inertia_for_kdl():
    for text, root in ((husky_description(), 'base_link'), (xarm6_description(), 'link_base')):
        robot = ET.fromstring(text)
        link = [l for l in robot.findall('link') if l.get('name') == root][0]
        assert link.find('inertial') is None and link.find('visual') is not None


def test_husky_root_can_take_the_simulators_base_frame():
    robot = ET.fromstring(husky_description(base_frame='husky_base'))
    assert root_link(robot) == 'husky_base'
    assert 'base_link' not in {l.get('name') for l in robot.findall('link')}
    assert parent_of(robot, 'front_left_wheel_link') == 'husky_base'
    with pytest.raises(DescriptionError, match='already has a link'):
        husky_description(base_frame='imu_link')


def test_xarm6_is_rooted_at_link_base_with_the_simulators_joint_names():
    robot = ET.fromstring(xarm6_description())
    assert root_link(robot) == 'link_base'
    assert 'world' not in {l.get('name') for l in robot.findall('link')}
    revolute = tuple(n for n, j in joints(robot).items() if j.get('type') == 'revolute')
    assert revolute == XARM6_JOINTS  # what the simulator's Arm publishes
    assert_meshes_are_existing_files(robot)


@pytest.fixture
def data_copy(tmp_path):
    """A copy of pybullet_data's husky folder to break."""
    shutil.copytree(os.path.join(data_path(), 'husky'), str(tmp_path / 'husky'))
    return tmp_path


def test_a_missing_mesh_is_named(data_copy):
    os.remove(str(data_copy / 'husky' / 'meshes' / 'wheel.stl'))
    with pytest.raises(DescriptionError, match='mesh meshes/wheel.stl not found'):
        husky_description(root=str(data_copy))


def test_a_missing_or_broken_urdf_is_named(data_copy, tmp_path):
    with pytest.raises(DescriptionError, match='cannot read the URDF .*xarm6_robot.urdf'):
        xarm6_description(root=str(tmp_path))
    (data_copy / 'husky' / 'husky.urdf').write_text('<robot><link name="a">')
    with pytest.raises(DescriptionError, match='husky.urdf is not valid XML'):
        husky_description(root=str(data_copy))


def test_robot_description_script_prints_the_urdf_and_refuses_unknown_robots():
    script = os.path.join(ROOT, 'scripts', 'robot_description.py')
    out = subprocess.run([sys.executable, script, 'husky', '--base-frame', 'base_link'], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert root_link(ET.fromstring(out.stdout)) == 'base_link'
    assert 'pybullet build time' not in out.stderr  # roslaunch shows a command's stderr
    out = subprocess.run([sys.executable, script, 'xarm6'], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0 and root_link(ET.fromstring(out.stdout)) == 'link_base'
    out = subprocess.run([sys.executable, script, 'husky', '--base-frame', 'imu_link'], capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 2 and 'already has a link' in out.stderr
    assert subprocess.run([sys.executable, script, 'drone'], capture_output=True, timeout=60).returncode == 2


# --- the pan-tilt, written here ---------------------------------------------------------------

def test_pan_tilt_urdf_joints_match_pan_tilt_sim():
    """pan_tilt_sim.py publishes pan_joint/tilt_joint, limits pan +-1.57, tilt -0.5..0.8 (its defaults)."""
    robot = ET.parse(PAN_TILT_URDF).getroot()
    assert root_link(robot) == 'pan_tilt_base'
    movable = {n: j for n, j in joints(robot).items() if j.get('type') != 'fixed'}
    assert sorted(movable) == ['pan_joint', 'tilt_joint']
    limits = {n: (float(j.find('limit').get('lower')), float(j.find('limit').get('upper'))) for n, j in movable.items()}
    assert limits == {'pan_joint': (-1.57, 1.57), 'tilt_joint': (-0.5, 0.8)}
    # REP 103 pan (left positive, about +z); tilt up positive: about -y for a camera looking along +x.
    assert movable['pan_joint'].find('axis').get('xyz') == '0 0 1'
    assert movable['tilt_joint'].find('axis').get('xyz') == '0 -1 0'
    # the optical frame, the frame_id hand_follower.launch gives the publisher
    assert parent_of(robot, 'pan_tilt_camera_optical_frame') == 'pan_tilt_camera_link'


# --- robots started together -------------------------------------------------------------------

def launch_arg_default(launch, arg):
    tree = ET.parse(os.path.join(ROOT, 'launch', launch)).getroot()
    return next(a.get('default') for a in tree.iter('arg') if a.get('name') == arg)


def test_the_robots_links_are_distinct_and_no_other_nodes_frame():
    """sim.launch's Husky and xarm6 and hand_follower.launch's pan-tilt share one TF tree
    without tf_prefix: no link name of one robot is another's, nor a frame the package's
    other nodes publish by default (the odometry frame, the demo's and the perception node's
    `camera`, the fingertip path's image frame, the drone's frames)."""
    robots = {'husky': husky_description(), 'xarm6': xarm6_description(), 'pan_tilt': open(PAN_TILT_URDF).read()}
    links = {name: {l.get('name') for l in ET.fromstring(text).findall('link')} for name, text in robots.items()}
    names = sorted(links)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            assert not links[a] & links[b], (a, b, links[a] & links[b])
    others = {launch_arg_default('sim.launch', 'odom_frame'), launch_arg_default('rviz.launch', 'camera_frame'),
              launch_arg_default('rviz.launch', 'camera_parent'), launch_arg_default('mediapipe.launch', 'frame_id'),
              launch_arg_default('operator.launch', 'frame_id'),
              launch_arg_default('fingertip_trajectory.launch', 'frame_id'), 'drone/odom', 'drone/base_link'}
    assert others == {'odom', 'camera', 'camera_image', 'drone/odom', 'drone/base_link'}
    for name, robot_links in links.items():
        assert not robot_links & others, (name, robot_links & others)
    assert all(l.startswith('pan_tilt_') for l in links['pan_tilt']), links['pan_tilt']

