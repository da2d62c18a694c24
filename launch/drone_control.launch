<launch>
  <!-- Drone steering by hand gestures (config/drone_gestures.yaml).
         rules, simulated drone:  roslaunch sk_tracking drone_control.launch
         video file, looped:      roslaunch sk_tracking drone_control.launch source:=/path/clip.mp4 loop:=true
         learned interpreter:     interpreter:=learned model:=drone_hands
         a real drone driver on takeoff/land/emergency/flip and drone/cmd_vel: sim:=false
                                  (cmd_vel_topic:=/your_driver/cmd_vel to remap the Twist) -->
  <arg name="perception" default="true" doc="start the holistic publisher (mediapipe.launch, hands solution)"/>
  <arg name="source" default="0" doc="camera index, /dev/videoN, video file, image folder or topic:NAME"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="landmarks_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="cmd_vel_topic" default="drone/cmd_vel" doc="the drone's Twist (the simulated drone follows it)"/>
  <arg name="odom_topic" default="drone/odom" doc="the simulated drone's nav_msgs/Odometry"/>
  <arg name="config" default="$(find sk_tracking)/config/drone_gestures.yaml" doc="gesture -> drone command YAML"/>
  <arg name="interpreter" default="rules" doc="rules or learned"/>
  <arg name="model" default="drone_hands" doc="learned only: bundle name in data_dir/models, or a path"/>
  <arg name="data_dir" default="~/.ros/sk_tracking" doc="where models are looked up"/>
  <arg name="timeout_s" default="0.5" doc="no landmarks this long zeroes the motion"/>
  <arg name="sim" default="true" doc="start the simulated drone"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="solution" value="hands"/>
    <arg name="topic" value="$(arg landmarks_topic)"/>
  </include>
  <node pkg="sk_tracking" type="drone_control.py" name="drone_control" output="screen" clear_params="true">
    <remap from="H_Topic" to="$(arg landmarks_topic)"/>
    <remap from="drone/cmd_vel" to="$(arg cmd_vel_topic)"/>
    <param name="config" value="$(arg config)"/>
    <param name="interpreter" value="$(arg interpreter)"/>
    <param name="model" value="$(arg model)" type="str"/>
    <param name="data_dir" value="$(arg data_dir)"/>
    <param name="timeout_s" value="$(arg timeout_s)"/>
  </node>
  <node if="$(arg sim)" pkg="sk_tracking" type="drone_sim.py" name="drone_sim" output="screen" clear_params="true">
    <remap from="drone/cmd_vel" to="$(arg cmd_vel_topic)"/>
    <remap from="drone/odom" to="$(arg odom_topic)"/>
  </node>
</launch>
