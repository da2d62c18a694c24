<launch>
  <!-- Arm poses: the arm manual's poses -> JointTrajectory on `arm/command` (the simulator's xarm6 follows it).
         camera:      roslaunch sk_tracking arm_poses.launch
         video file:  roslaunch sk_tracking arm_poses.launch source:=/path/clip.mp4 loop:=true
         H_Topic from elsewhere: perception:=false -->
  <arg name="perception" default="true" doc="start the holistic publisher (mediapipe.launch, pose solution)"/>
  <arg name="source" default="0" doc="camera index, /dev/videoN, video file, image folder or topic:NAME"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="solution" default="pose" doc="holistic or pose (the poses need pose landmarks)"/>
  <arg name="holistic_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="arm_topic" default="arm/command" doc="trajectory_msgs/JointTrajectory out"/>
  <arg name="config" default="$(find sk_tracking)/config/arm_poses.yaml" doc="pose -> joint targets YAML"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="solution" value="$(arg solution)"/>
    <arg name="topic" value="$(arg holistic_topic)"/>
  </include>
  <node pkg="sk_tracking" type="arm_poses.py" name="arm_poses" output="screen" clear_params="true">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <remap from="arm/command" to="$(arg arm_topic)" />
    <param name="config" value="$(arg config)" />
  </node>
</launch>
