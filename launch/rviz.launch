<launch>
  <!-- RViz on the robot's world (rviz/sk_tracking.rviz, fixed frame odom): the robot model
       (robot_description), TF, the base's path (odom_path, from odom by the odom_path node),
       the skeleton markers (/skeleton, frame camera) and the annotated image
       (/annotated_image). demo.launch and sim.launch include it with rviz:=true; alone:
         roslaunch sk_tracking rviz.launch
       The camera frame stands in odom by a static transform (static_frame.py) when
       camera:=true (the demo's default: where the person is seen from); roll, pitch and yaw
       in degrees about odom's axes, roll first. The camera frame has body axes (x ahead, y
       left, z up; the perception node's camera_convention body). The defaults stand it 1 m
       above the base's start, looking along the base's first heading (odom's +x): the
       person seen stands ahead of the robot, upright. -->
  <arg name="config" default="$(find sk_tracking)/rviz/sk_tracking.rviz" doc="the RViz display config"/>
  <arg name="odom_topic" default="odom" doc="nav_msgs/Odometry the path is made from"/>
  <arg name="path_topic" default="odom_path" doc="nav_msgs/Path of the base (rviz/sk_tracking.rviz shows /odom_path)"/>
  <arg name="camera" default="false" doc="publish the camera frame's place in camera_parent (static)"/>
  <arg name="camera_frame" default="camera" doc="the frame the skeleton markers are in"/>
  <arg name="camera_parent" default="odom" doc="the frame the camera stands in"/>
  <arg name="camera_x" default="0.0" doc="camera position in camera_parent (m)"/>
  <arg name="camera_y" default="0.0" doc="camera position in camera_parent (m)"/>
  <arg name="camera_z" default="1.0" doc="camera position in camera_parent (m)"/>
  <arg name="camera_roll_deg" default="0" doc="camera rotation about camera_parent's x (deg, first)"/>
  <arg name="camera_pitch_deg" default="0" doc="camera rotation about camera_parent's y (deg, second)"/>
  <arg name="camera_yaw_deg" default="0" doc="camera rotation about camera_parent's z (deg, last)"/>

  <node pkg="sk_tracking" type="odom_path.py" name="odom_path" clear_params="true">
    <remap from="odom" to="$(arg odom_topic)"/>
    <remap from="odom_path" to="$(arg path_topic)"/>
  </node>
  <node if="$(arg camera)" pkg="sk_tracking" type="static_frame.py" name="camera_frame" clear_params="true">
    <param name="parent_frame" value="$(arg camera_parent)" type="str"/>
    <param name="child_frame" value="$(arg camera_frame)" type="str"/>
    <param name="x" value="$(arg camera_x)"/>
    <param name="y" value="$(arg camera_y)"/>
    <param name="z" value="$(arg camera_z)"/>
    <param name="roll_deg" value="$(arg camera_roll_deg)"/>
    <param name="pitch_deg" value="$(arg camera_pitch_deg)"/>
    <param name="yaw_deg" value="$(arg camera_yaw_deg)"/>
  </node>
  <!-- not required: closing the window leaves the robot running -->
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(arg config)" clear_params="true"/>
</launch>
