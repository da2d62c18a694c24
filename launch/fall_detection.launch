<launch>
  <!-- Fall detection: alarm on `alarm` (sk_tracking/Alarm) and the sway Twist on `cmd_vel`. -->
  <arg name="holistic_topic" default="H_Topic" />
  <arg name="cmd_vel_topic" default="cmd_vel" />
  <arg name="margin_px" default="120" />
  <node pkg="sk_tracking" type="fall_detector.py" name="fall_detector" output="screen">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)" />
    <param name="margin_px" value="$(arg margin_px)" />
    <param name="sway_speed_mps" value="0.2" />
    <param name="timeout_s" value="1.0" />
  </node>
</launch>
