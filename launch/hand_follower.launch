<launch>
  <!-- Pan-tilt hand following: the hand centre drives PID joint targets on pan_tilt/command.
         with the simulated pan-tilt (default): roslaunch sk_tracking hand_follower.launch
         video file, looped:  roslaunch sk_tracking hand_follower.launch source:=/path/clip.mp4 loop:=true
         a real pan-tilt listening on pan_tilt/command: sim:=false
       The head is a robot of its own in pan_tilt/: pan_tilt/robot_description
       (urdf/pan_tilt.urdf: pan_tilt_base -> pan_tilt_pan_link -> pan_tilt_tilt_link
       -> pan_tilt_camera_link -> pan_tilt_camera_optical_frame), pan_tilt/robot_state_publisher
       (robot_state_publisher:=true) publishing its links from pan_tilt/joint_states, of the
       pan-tilt simulated or real; so it starts beside sim.launch's husky/ and xarm/. -->
  <arg name="perception" default="true" doc="start the holistic publisher (mediapipe.launch, hands solution)"/>
  <arg name="source" default="0" doc="camera index, /dev/videoN, video file, image folder or topic:NAME"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="landmarks_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="command_topic" default="pan_tilt/command" doc="sensor_msgs/JointState targets out"/>
  <arg name="sim" default="true" doc="start the simulated pan-tilt"/>
  <arg name="horizontal_fov_deg" default="60.0" doc="camera's horizontal field of view, for hand_centre/camera_info's K"/>
  <arg name="pan_min" default="-1.57" doc="pan joint lower limit (rad)"/>
  <arg name="pan_max" default="1.57" doc="pan joint upper limit (rad)"/>
  <arg name="tilt_min" default="-0.5" doc="tilt joint lower limit (rad)"/>
  <arg name="tilt_max" default="0.8" doc="tilt joint upper limit (rad)"/>
  <arg name="kp" default="1.5" doc="PID proportional gain (pan and tilt)"/>
  <arg name="ki" default="0.2" doc="PID integral gain (pan and tilt)"/>
  <arg name="kd" default="0.02" doc="PID derivative gain (pan and tilt)"/>
  <arg name="robot_state_publisher" default="true" doc="load urdf/pan_tilt.urdf as robot_description and publish its links from joint_states"/>
  <arg name="joint_states_topic" default="joint_states" doc="the pan-tilt's sensor_msgs/JointState (pan_joint, tilt_joint); a relative name is in pan_tilt/ (pan_tilt/joint_states)"/>
  <arg name="frame_id" default="pan_tilt_camera_optical_frame" doc="the perception node's frame_id: the head's optical frame (urdf/pan_tilt.urdf), so the landmarks and hand_centre hang on the head"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="solution" value="hands"/>
    <arg name="topic" value="$(arg landmarks_topic)"/>
    <arg name="frame_id" value="$(arg frame_id)"/>
  </include>
  <node pkg="sk_tracking" type="hand_follower.py" name="hand_follower" output="screen" clear_params="true">
    <remap from="H_Topic" to="$(arg landmarks_topic)"/>
    <remap from="pan_tilt/command" to="$(arg command_topic)"/>
    <param name="horizontal_fov_deg" value="$(arg horizontal_fov_deg)"/>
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
  <node if="$(arg sim)" pkg="sk_tracking" type="pan_tilt_sim.py" name="pan_tilt_sim" output="screen" clear_params="true">
    <remap from="pan_tilt/command" to="$(arg command_topic)"/>
    <remap from="joint_states"
           to="$(eval joint_states_topic if joint_states_topic.startswith('/') else 'pan_tilt/' + joint_states_topic)"/>
    <param name="pan_min" value="$(arg pan_min)"/>
    <param name="pan_max" value="$(arg pan_max)"/>
    <param name="tilt_min" value="$(arg tilt_min)"/>
    <param name="tilt_max" value="$(arg tilt_max)"/>
  </node>
  <group if="$(arg robot_state_publisher)" ns="pan_tilt">
    <param name="robot_description" textfile="$(find sk_tracking)/urdf/pan_tilt.urdf"/>
    <!-- in pan_tilt/: a relative joint_states_topic is taken here, as pan_tilt_sim's above -->
    <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" clear_params="true">
      <remap from="joint_states" to="$(arg joint_states_topic)"/>
    </node>
  </group>
</launch>
