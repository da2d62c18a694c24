<launch>
  <!-- Drone steering by hand gestures (config/drone_gestures.yaml).
         rules, simulated drone:  roslaunch sk_tracking drone_control.launch
         learned interpreter:     interpreter:=learned model:=drone_hands
         a real drone driver on takeoff/land/emergency/flip/cmd_vel: sim:=false -->
  <arg name="perception" default="true" doc="start the holistic publisher (hands solution)"/>
  <arg name="source" default=""/>
  <arg name="landmarks_topic" default="H_Topic"/>
  <arg name="config" default="$(find sk_tracking)/config/drone_gestures.yaml"/>
  <arg name="interpreter" default="rules" doc="rules or learned"/>
  <arg name="model" default="" doc="bundle name or path under data_dir (learned)"/>
  <arg name="data_dir" default="~/.ros/sk_tracking"/>
  <arg name="timeout_s" default="0.5"/>
  <arg name="sim" default="true" doc="start the simulated drone"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="solution" value="hands"/>
    <arg name="topic" value="$(arg landmarks_topic)"/>
  </include>
  <node pkg="sk_tracking" type="drone_control.py" name="drone_control" output="screen">
    <remap from="H_Topic" to="$(arg landmarks_topic)"/>
    <param name="config" value="$(arg config)"/>
    <param name="interpreter" value="$(arg interpreter)"/>
    <param name="model" value="$(arg model)" type="str"/>
    <param name="data_dir" value="$(arg data_dir)"/>
    <param name="timeout_s" value="$(arg timeout_s)"/>
  </node>
  <node if="$(arg sim)" pkg="sk_tracking" type="drone_sim.py" name="drone_sim" output="screen"/>
</launch>
