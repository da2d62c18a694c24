<launch>
  <!-- The live loop: publisher (camera or video) -> detector (trained bundle) -> robot control.
         roslaunch sk_tracking detect.launch model:=demo
         roslaunch sk_tracking detect.launch model:=demo source:=/path/clip.mp4 robot:=$(rospack find sk_tracking)/config/robots/summit_xl_slow.yaml
       Gestures map to actions through `actions` (config/actions.yaml: GO, BACK, LEFT, RIGHT,
       STOP); robot control publishes Twist on cmd_vel and /summit_xl_control/cmd_vel (robot
       config) and stops on timeout, when nobody is seen and on shutdown. -->
  <arg name="webcam" default="0" doc="camera index or /dev/videoN: the default source"/>
  <arg name="source" default="$(arg webcam)" doc="camera index, /dev/videoN, video, folder, topic:NAME, performance:FILE or bag:FILE[:TOPIC] (a recorded image or H_Topic topic; exact in video time)"/>
  <arg name="roi" default="none" doc="crop x,y,w,h in pixels before MediaPipe; none: the whole frame"/>
  <arg name="camera_info_url" default="none" doc="calibration file of the camera (camera_calibration YAML) for the skeleton in RViz; none: see mediapipe.launch"/>
  <arg name="solution" default="holistic" doc="holistic, hands or pose (as the model was trained)"/>
  <arg name="enable_right_hand" default="enable" doc="enable or disable: the right hand in every message"/>
  <arg name="enable_left_hand" default="enable" doc="enable or disable: the left hand in every message"/>
  <arg name="enable_pose" default="enable" doc="enable or disable: the body pose in every message"/>
  <arg name="realtime" default="true" doc="video files: pace at the video's frame rate (false: as fast as possible)"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="mirrored" default="false" doc="true when the input is a mirrored selfie image"/>
  <arg name="display" default="false" doc="show the publisher's OpenCV window"/>
  <arg name="model" doc="bundle name in data_dir/models, or a path"/>
  <arg name="data_dir" default="~/.ros/sk_tracking" doc="where models (data_dir/models) live"/>
  <arg name="allow_outside_data_dir" default="false" doc="load a model from outside data_dir (it can run code)"/>
  <arg name="actions" default="$(find sk_tracking)/config/actions.yaml" doc="class -> action map"/>
  <arg name="threshold" default="0.7" doc="minimum class probability (the detector's threshold)"/>
  <arg name="smoothing_frames" default="2" doc="consecutive frames a class must hold before it is published"/>
  <arg name="robot" default="$(find sk_tracking)/config/robots/summit_xl.yaml" doc="robot control parameters"/>
  <arg name="overlay" default="true" doc="draw CLASS/PROB on the annotated frames (gesture_image)"/>
  <arg name="publisher_required" default="false" doc="end everything when the publisher ends"/>
  <arg name="video_time" default="false" doc="replay a recorded source in video time (see mediapipe.launch); sets /use_sim_time"/>
  <arg name="sync_topics" default="/robot_control/acted" doc="video time: topics acknowledging each frame"/>
  <arg name="clock_sync_topics" default="none" doc="video time: topics that must reach each /clock first; none: wait for nothing"/>
  <arg name="sync_timeout_s" default="10.0" doc="video time: longest wall-clock wait for one acknowledgement"/>
  <arg name="workers" default="1" doc="the publisher's MediaPipe worker processes, 1-8 (see mediapipe.launch)"/>

  <!-- video time: every node of this launch follows the publisher's /clock; /use_sim_time
       is put back (deleted when it was not set) when the launch ends -->
  <include if="$(arg video_time)" file="$(find sk_tracking)/launch/sim_time.launch">
    <arg name="value" value="true"/>
  </include>

  <include file="$(find sk_tracking)/launch/mediapipe.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="webcam" value="$(arg webcam)"/>
    <arg name="roi" value="$(arg roi)"/>
    <arg name="camera_info_url" value="$(arg camera_info_url)"/>
    <arg name="solution" value="$(arg solution)"/>
    <arg name="enable_right_hand" value="$(arg enable_right_hand)"/>
    <arg name="enable_left_hand" value="$(arg enable_left_hand)"/>
    <arg name="enable_pose" value="$(arg enable_pose)"/>
    <arg name="realtime" value="$(arg realtime)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="mirrored" value="$(arg mirrored)"/>
    <arg name="display" value="$(arg display)"/>
    <arg name="required" value="$(arg publisher_required)"/>
    <arg name="video_time" value="$(arg video_time)"/>
    <arg name="sync_topics" value="$(arg sync_topics)" if="$(arg video_time)"/>
    <arg name="clock_sync_topics" value="$(arg clock_sync_topics)" if="$(arg video_time)"/>
    <arg name="sync_timeout_s" value="$(arg sync_timeout_s)"/>
    <arg name="workers" value="$(arg workers)"/>
  </include>

  <include file="$(find sk_tracking)/launch/detector.launch">
    <arg name="model" value="$(arg model)"/>
    <arg name="data_dir" value="$(arg data_dir)"/>
    <arg name="allow_outside_data_dir" value="$(arg allow_outside_data_dir)"/>
    <arg name="actions" value="$(arg actions)"/>
    <arg name="threshold" value="$(arg threshold)"/>
    <arg name="smoothing_frames" value="$(arg smoothing_frames)"/>
    <arg name="image_topic" value="annotated_image" if="$(arg overlay)"/>
  </include>

  <include file="$(find sk_tracking)/launch/robot_control.launch">
    <arg name="robot" value="$(arg robot)"/>
  </include>
</launch>
