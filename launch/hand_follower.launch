<launch>
  <!-- Pan-tilt hand following: the hand centre drives PID joint targets.
         with the simulated pan-tilt (default): roslaunch sk_tracking hand_follower.launch
         a real pan-tilt listening on pan_tilt/command: sim:=false -->
  <arg name="perception" default="true" doc="start the holistic publisher (hands solution)"/>
  <arg name="source" default=""/>
  <arg name="landmarks_topic" default="H_Topic"/>
  <arg name="sim" default="true" doc="start the simulated pan-tilt"/>
  <arg name="pan_min" default="-1.57"/>
  <arg name="pan_max" default="1.57"/>
  <arg name="tilt_min" default="-0.5"/>
  <arg name="tilt_max" default="0.8"/>
  <arg name="kp" default="1.5"/>
  <arg name="ki" default="0.2"/>
  <arg name="kd" default="0.02"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="solution" value="hands"/>
    <arg name="topic" value="$(arg landmarks_topic)"/>
  </include>
  <node pkg="sk_tracking" type="hand_follower.py" name="hand_follower" output="screen">
    <remap from="H_Topic" to="$(arg landmarks_topic)"/>
    <param name="pan_min" value="$(arg pan_min)"/>
    <param name="pan_max" value="$(arg pan_max)"/>
    <param name="tilt_min" value="$(arg tilt_min)"/>
    <param name="tilt_max" value="$(arg tilt_max)"/>
    <param name="pan_kp" value="$(arg kp)"/>
    <param name="pan_ki" value="$(arg ki)"/>
    <param name="pan_kd" value="$(arg kd)"/>
    <param name="tilt_kp" value="$(arg kp)"/>
    <param name="tilt_ki" value="$(arg ki)"/>
    <param name="tilt_kd" value="$(arg kd)"/>
  </node>
  <node if="$(arg sim)" pkg="sk_tracking" type="pan_tilt_sim.py" name="pan_tilt_sim" output="screen">
    <param name="pan_min" value="$(arg pan_min)"/>
    <param name="pan_max" value="$(arg pan_max)"/>
    <param name="tilt_min" value="$(arg tilt_min)"/>
    <param name="tilt_max" value="$(arg tilt_max)"/>
  </node>
</launch>
