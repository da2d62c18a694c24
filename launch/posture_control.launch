<launch>
  <!-- Posture control: raised limbs -> Gesture on `gesture`; robot_control (robot_control.launch)
       turns it into Twist. The holistic publisher (pose solution) starts with it unless
       perception:=false (H_Topic from elsewhere).
         camera:      roslaunch sk_tracking posture_control.launch
         video file:  roslaunch sk_tracking posture_control.launch source:=/path/clip.mp4 loop:=true -->
  <arg name="perception" default="true" doc="start the holistic publisher (mediapipe.launch, pose solution)"/>
  <arg name="source" default="0" doc="camera index, /dev/videoN, video file, image folder or topic:NAME"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="solution" default="pose" doc="holistic or pose (the rules need pose landmarks)"/>
  <arg name="holistic_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="gesture_topic" default="gesture" doc="sk_tracking/Gesture out"/>
  <arg name="hold_frames" default="3" doc="consecutive frames a posture must hold before it is published"/>
  <arg name="arm_ratio_max" default="1.0" doc="an arm is raised when |hip-shoulder|^2 / |hip-wrist|^2 is below this"/>
  <arg name="leg_ratio_max" default="2.0" doc="a leg is raised when |hip-ankle|^2 / |ankle-knee|^2 is below this (about 4 standing)"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="solution" value="$(arg solution)"/>
    <arg name="topic" value="$(arg holistic_topic)"/>
  </include>
  <node pkg="sk_tracking" type="posture_control.py" name="posture_control" output="screen" clear_params="true">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <remap from="gesture" to="$(arg gesture_topic)" />
    <param name="hold_frames" value="$(arg hold_frames)" />
    <param name="arm_ratio_max" value="$(arg arm_ratio_max)" />
    <param name="leg_ratio_max" value="$(arg leg_ratio_max)" />
  </node>
</launch>
