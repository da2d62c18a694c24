<launch>
  <!-- Robomaster rc car: arm gestures -> /cmd_command -> averaged Twist on cmd_vel; the gimbal tracks the user. -->
  <arg name="holistic_topic" default="H_Topic" />
  <arg name="cmd_vel_topic" default="cmd_vel" />
  <arg name="command_topic" default="/cmd_command" />
  <arg name="gimbal_topic" default="gimbal/cmd_speed" />
  <arg name="joint_states_topic" default="joint_states" />
  <arg name="velocity_speed" default="0.3" />
  <arg name="direction_speed" default="0.8" />
  <arg name="tracking" default="true" />
  <node pkg="sk_tracking" type="rccar_command.py" name="rccar_command" output="screen">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <param name="command_topic" value="$(arg command_topic)" />
  </node>
  <node pkg="sk_tracking" type="rccar_movement.py" name="rccar_movement" output="screen">
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)" />
    <param name="command_topic" value="$(arg command_topic)" />
    <param name="velocity_speed" value="$(arg velocity_speed)" />
    <param name="direction_speed" value="$(arg direction_speed)" />
  </node>
  <!-- user tracking: off for a camera without a gimbal -->
  <node if="$(arg tracking)" pkg="sk_tracking" type="user_tracking.py" name="user_tracking" output="screen">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <remap from="gimbal/cmd_speed" to="$(arg gimbal_topic)" />
    <remap from="joint_states" to="$(arg joint_states_topic)" />
  </node>
</launch>
