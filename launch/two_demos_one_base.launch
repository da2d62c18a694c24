<launch>
  <!-- Two demos, one base: robot control (gestures from posture_control's body rules, or from
       any Gesture source on `gesture`) and fall detection's sway drive one base through
       cmd_vel_mux (config/cmd_vel_mux.yaml): the sway (priority 200) wins over the gestures
       (100); the fall alarm is a lock (150): while someone is down the gestures cannot drive,
       the sway still does; an input silent for its timeout is ignored; every input silent:
       zero, three times, then nothing. One perception node (pose solution) feeds both demos.
         camera + simulated Husky:  roslaunch sk_tracking two_demos_one_base.launch
         a video file:              roslaunch sk_tracking two_demos_one_base.launch source:=/path/clip.mp4 loop:=true
         a real base on /cmd_vel:   roslaunch sk_tracking two_demos_one_base.launch sim:=false cmd_vel_topic:=/cmd_vel
         trained gestures instead:  posture:=false, and detector.launch publishing on `gesture` -->
  <arg name="perception" default="true" doc="start the holistic publisher (mediapipe.launch, pose solution)"/>
  <arg name="source" default="0" doc="camera index, /dev/videoN, video file, image folder or topic:NAME"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="holistic_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="posture" default="true" doc="make the gestures with posture_control (body rules); false: Gesture on `gesture` from elsewhere"/>
  <arg name="robot" default="$(find sk_tracking)/config/robots/sim_husky.yaml" doc="robot control parameters (its cmd_vel is the mux's gestures input)"/>
  <arg name="config" default="$(find sk_tracking)/config/cmd_vel_mux.yaml" doc="the mux's inputs (priorities, timeouts) and locks"/>
  <arg name="cmd_vel_topic" default="cmd_vel" doc="the base's Twist: the mux's output"/>
  <arg name="stop_repeats" default="3" doc="zeros the mux sends when every input has gone silent"/>
  <arg name="sim" default="true" doc="start the simulated Husky (sim.launch) on cmd_vel_topic"/>

  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="solution" value="pose"/>
    <arg name="topic" value="$(arg holistic_topic)"/>
  </include>

  <include if="$(arg posture)" file="$(find sk_tracking)/launch/posture_control.launch">
    <arg name="perception" value="false"/>
    <arg name="holistic_topic" value="$(arg holistic_topic)"/>
  </include>

  <!-- Robot control publishes on the mux's `gestures/cmd_vel` input (config/cmd_vel_mux.yaml)
       instead of the base's topic; the Summit XL's absolute topic is remapped away too, so a
       robot YAML that lists it cannot drive a base around the mux. -->
  <group>
    <remap from="cmd_vel" to="gestures/cmd_vel"/>
    <remap from="/summit_xl_control/cmd_vel" to="gestures/summit_xl_control/cmd_vel"/>
    <include file="$(find sk_tracking)/launch/robot_control.launch">
      <arg name="robot" value="$(arg robot)"/>
    </include>
  </group>

  <!-- The sway on its own `fall/cmd_vel` (the mux's fall_sway input), the alarm on `alarm` (the lock). -->
  <include file="$(find sk_tracking)/launch/fall_detection.launch">
    <arg name="perception" value="false"/>
    <arg name="holistic_topic" value="$(arg holistic_topic)"/>
    <arg name="cmd_vel_topic" value="fall/cmd_vel"/>
    <arg name="alarm_topic" value="alarm"/>
  </include>

  <node pkg="sk_tracking" type="cmd_vel_mux.py" name="cmd_vel_mux" output="screen" clear_params="true">
    <!-- read by the node itself, strictly (duplicate keys, unknown keys: exit 2 naming the line) -->
    <param name="config" value="$(arg config)" type="str"/>
    <param name="output_topic" value="$(arg cmd_vel_topic)" type="str"/>
    <param name="stop_repeats" value="$(arg stop_repeats)"/>
  </node>

  <include if="$(arg sim)" file="$(find sk_tracking)/launch/sim.launch">
    <arg name="cmd_vel_topic" value="$(arg cmd_vel_topic)"/>
    <arg name="arm" value="false"/>
  </include>
</launch>
