<launch>
  <!-- Arm poses: the arm manual's poses -> JointTrajectory on `arm/command` (the simulator's xarm6 follows it). -->
  <arg name="holistic_topic" default="H_Topic" />
  <arg name="arm_topic" default="arm/command" />
  <arg name="config" default="$(find sk_tracking)/config/arm_poses.yaml" />
  <node pkg="sk_tracking" type="arm_poses.py" name="arm_poses" output="screen">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <remap from="arm/command" to="$(arg arm_topic)" />
    <param name="config" value="$(arg config)" />
  </node>
</launch>
