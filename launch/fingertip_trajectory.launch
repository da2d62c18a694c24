<launch>
  <!-- Fingertip trajectory game: hold "one" (index up) to start drawing with the index
       tip, "two" moves without drawing, "five" (open palm) clears. The path (nav_msgs/Path
       on `trajectory`) is in normalised image coordinates, frame `frame_id` (see README).
         camera:       roslaunch sk_tracking fingertip_trajectory.launch
         video file:   roslaunch sk_tracking fingertip_trajectory.launch source:=/path/clip.mp4 loop:=true
         no perception (H_Topic from elsewhere): perception:=false -->
  <arg name="perception" default="true" doc="start the holistic publisher (mediapipe.launch, hands solution)"/>
  <arg name="source" default="0" doc="camera index, /dev/videoN, video file, image folder or topic:NAME"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="landmarks_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="image_topic" default="annotated_image" doc="image the trajectory is drawn on"/>
  <arg name="hand" default="any" doc="right_hand, left_hand or any"/>
  <arg name="start_frames" default="5" doc="frames 'one' must hold before drawing starts"/>
  <arg name="min_step_px" default="5.0" doc="smallest fingertip move (pixels) that adds a point"/>
  <arg name="frame_id" default="camera_image" doc="frame of the normalised-image Path"/>
  <include if="$(arg perception)" file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="solution" value="hands"/>
    <arg name="topic" value="$(arg landmarks_topic)"/>
    <arg name="image_topic" value="$(arg image_topic)"/>
  </include>
  <node pkg="sk_tracking" type="fingertip_trajectory.py" name="fingertip_trajectory" output="screen"
        clear_params="true">
    <remap from="H_Topic" to="$(arg landmarks_topic)"/>
    <remap from="image" to="$(arg image_topic)"/>
    <param name="hand" value="$(arg hand)"/>
    <param name="start_frames" value="$(arg start_frames)"/>
    <param name="min_step_px" value="$(arg min_step_px)"/>
    <param name="frame_id" value="$(arg frame_id)"/>
  </node>
</launch>
