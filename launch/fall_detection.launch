<launch>
  <!-- Fall detection: alarm on `alarm` (sk_tracking/Alarm, latched, inactive until the
       first fall) and the sway Twist on the detector's own `fall/cmd_vel`.
         camera:        roslaunch sk_tracking fall_detection.launch
         drive a base:  roslaunch sk_tracking fall_detection.launch cmd_vel_topic:=/cmd_vel
         H_Topic from elsewhere: perception:=false -->
  <arg name="perception" default="true" doc="start the holistic publisher (mediapipe.launch, pose solution)"/>
  <arg name="source" default="0" doc="camera index, /dev/videoN, video file, image folder or topic:NAME"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="solution" default="pose" doc="holistic or pose (the rule needs pose landmarks)"/>
  <arg name="holistic_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="cmd_vel_topic" default="fall/cmd_vel" doc="the sway's Twist; remap to the base's topic to move it"/>
  <arg name="alarm_topic" default="alarm" doc="sk_tracking/Alarm out (latched)"/>
  <arg name="margin_px" default="120" doc="hip this close (pixels) to the image bottom counts as down"/>
  <arg name="sway_speed_mps" default="0.2" doc="forward/back speed of the sway while the person is down"/>
  <arg name="timeout_s" default="1.0" doc="no landmarks this long stops the sway"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="solution" value="$(arg solution)"/>
    <arg name="topic" value="$(arg holistic_topic)"/>
  </include>
  <node pkg="sk_tracking" type="fall_detector.py" name="fall_detector" output="screen" clear_params="true">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <remap from="fall/cmd_vel" to="$(arg cmd_vel_topic)" />
    <remap from="alarm" to="$(arg alarm_topic)" />
    <param name="margin_px" value="$(arg margin_px)" />
    <param name="sway_speed_mps" value="$(arg sway_speed_mps)" />
    <param name="timeout_s" value="$(arg timeout_s)" />
  </node>
</launch>
