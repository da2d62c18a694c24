<launch>
  <!-- Fingertip trajectory game: hold "one" (index up) to start drawing with the index
       tip, "two" moves without drawing, "five" (open palm) clears.
         camera:       roslaunch sk_tracking fingertip_trajectory.launch
         video file:   roslaunch sk_tracking fingertip_trajectory.launch source:=/path/clip.mp4
         no perception (H_Topic from elsewhere): perception:=false -->
  <arg name="perception" default="true" doc="start the holistic publisher (hands solution)"/>
  <arg name="source" default="" doc="camera index, video, image folder or topic:NAME (see mediapipe.launch)"/>
  <arg name="landmarks_topic" default="H_Topic"/>
  <arg name="image_topic" default="annotated_image" doc="image the trajectory is drawn on"/>
  <arg name="hand" default="any" doc="right_hand, left_hand or any"/>
  <arg name="start_frames" default="5"/>
  <arg name="min_step_px" default="5.0"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="solution" value="hands"/>
    <arg name="topic" value="$(arg landmarks_topic)"/>
    <arg name="image_topic" value="$(arg image_topic)"/>
  </include>
  <node pkg="sk_tracking" type="fingertip_trajectory.py" name="fingertip_trajectory" output="screen">
    <remap from="H_Topic" to="$(arg landmarks_topic)"/>
    <remap from="image" to="$(arg image_topic)"/>
    <param name="hand" value="$(arg hand)"/>
    <param name="start_frames" value="$(arg start_frames)"/>
    <param name="min_step_px" value="$(arg min_step_px)"/>
  </node>
</launch>
