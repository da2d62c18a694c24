<?xml version="1.0"?>
<!-- A small pan-tilt camera head, written for sk_tracking (hand_follower.launch).
     Joint names and limits are pan_tilt_sim.py's and hand_follower.py's defaults:
       pan_joint   about +z, positive left (counter-clockwise seen from above, REP 103), -1.57..1.57 rad
       tilt_joint  about -y, positive up (the camera looks along +x),                   -0.5..0.8 rad
     (robot_state_publisher does not enforce limits; the nodes do.)
     Frames: pan_tilt_base (the root, on the mounting surface) -> pan_tilt_pan_link
     -> pan_tilt_tilt_link -> pan_tilt_camera_link (x forward, z up)
     -> pan_tilt_camera_optical_frame (z forward, x right, y down). Every link carries the
     robot's name, so the head's frames never collide with another robot's or another
     node's (the demo's `camera` frame, a camera driver's `camera_link`) when launches are
     started together; hand_follower.launch gives the holistic publisher the optical frame
     as frame_id, so the images and hand_centre/camera_info hang on the head. Dimensions
     are made up: about 10 cm tall. -->
<robot name="pan_tilt">
  <material name="dark"><color rgba="0.2 0.2 0.2 1.0"/></material>
  <material name="grey"><color rgba="0.6 0.6 0.6 1.0"/></material>
  <material name="lens"><color rgba="0.1 0.1 0.6 1.0"/></material>

  <link name="pan_tilt_base">
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><box size="0.08 0.08 0.04"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="pan_joint" type="revolute">
    <parent link="pan_tilt_base"/>
    <child link="pan_tilt_pan_link"/>
    <origin xyz="0 0 0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57" upper="1.57" effort="1.0" velocity="2.0"/>
  </joint>

  <link name="pan_tilt_pan_link">
    <visual>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><box size="0.03 0.07 0.05"/></geometry>
      <material name="grey"/>
    </visual>
  </link>

  <joint name="tilt_joint" type="revolute">
    <parent link="pan_tilt_pan_link"/>
    <child link="pan_tilt_tilt_link"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.5" upper="0.8" effort="1.0" velocity="2.0"/>
  </joint>

  <link name="pan_tilt_tilt_link">
    <visual>
      <origin xyz="0.01 0 0.0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.06 0.03"/></geometry>
      <material name="dark"/>
    </visual>
  </link>

  <joint name="camera_joint" type="fixed">
    <parent link="pan_tilt_tilt_link"/>
    <child link="pan_tilt_camera_link"/>
    <origin xyz="0.035 0 0" rpy="0 0 0"/>
  </joint>

  <link name="pan_tilt_camera_link">
    <visual>
      <origin xyz="0.005 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.01" length="0.01"/></geometry>
      <material name="lens"/>
    </visual>
  </link>

  <joint name="camera_optical_joint" type="fixed">
    <parent link="pan_tilt_camera_link"/>
    <child link="pan_tilt_camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5708 0 -1.5708"/>
  </joint>

  <link name="pan_tilt_camera_optical_frame"/>
</robot>
