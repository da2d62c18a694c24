<launch>
  <!-- Robomaster rc car: arm gestures -> /cmd_command -> averaged Twist on the car's own
       `rccar/cmd_vel`; the gimbal tracks the user.
         camera:           roslaunch sk_tracking rccar.launch
         drive the base:   roslaunch sk_tracking rccar.launch cmd_vel_topic:=/cmd_vel
         H_Topic from elsewhere: perception:=false -->
  <arg name="perception" default="true" doc="start the holistic publisher (mediapipe.launch, pose solution)"/>
  <arg name="source" default="0" doc="camera index, /dev/videoN, video file, image folder or topic:NAME"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="solution" default="pose" doc="holistic or pose (the commands need pose landmarks)"/>
  <arg name="holistic_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="cmd_vel_topic" default="rccar/cmd_vel" doc="the car's Twist; remap to the base's topic to move it"/>
  <arg name="command_topic" default="/cmd_command" doc="std_msgs/String direction,movement commands (the report's)"/>
  <arg name="gimbal_topic" default="gimbal/cmd_speed" doc="gimbal speed commands of user tracking"/>
  <arg name="joint_states_topic" default="joint_states" doc="the gimbal's joint states, read by user tracking"/>
  <arg name="velocity_speed" default="0.3" doc="m/s for a full forward/back command (at most 2)"/>
  <arg name="direction_speed" default="0.8" doc="rad/s for a full left/right command (at most 4; positive turns left)"/>
  <arg name="tracking" default="true" doc="start user tracking (false for a camera without a gimbal)"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="solution" value="$(arg solution)"/>
    <arg name="topic" value="$(arg holistic_topic)"/>
  </include>
  <node pkg="sk_tracking" type="rccar_command.py" name="rccar_command" output="screen" clear_params="true">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <param name="command_topic" value="$(arg command_topic)" />
  </node>
  <node pkg="sk_tracking" type="rccar_movement.py" name="rccar_movement" output="screen" clear_params="true">
    <remap from="rccar/cmd_vel" to="$(arg cmd_vel_topic)" />
    <param name="command_topic" value="$(arg command_topic)" />
    <param name="velocity_speed" value="$(arg velocity_speed)" />
    <param name="direction_speed" value="$(arg direction_speed)" />
  </node>
  <!-- user tracking: off for a camera without a gimbal -->
  <node if="$(arg tracking)" pkg="sk_tracking" type="user_tracking.py" name="user_tracking" output="screen"
        clear_params="true">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <remap from="gimbal/cmd_speed" to="$(arg gimbal_topic)" />
    <remap from="joint_states" to="$(arg joint_states_topic)" />
  </node>
</launch>
