<launch>
  <!-- The holistic publisher: MediaPipe landmarks of every frame on H_Topic.

       The original project's args keep their names and defaults (webcam 0, both hands
       and the pose enabled, the face mesh disabled) and are also set as the global
       parameters its tools read (/webcam, /enable_right_hand, ...).

       Modes:
         camera:        roslaunch sk_tracking mediapipe.launch webcam:=0
         video file:    roslaunch sk_tracking mediapipe.launch source:=/path/clip.mp4 realtime:=false
         image folder:  roslaunch sk_tracking mediapipe.launch source:=/path/photos/ static_image_mode:=true
         image topic:   roslaunch sk_tracking mediapipe.launch source:=topic:/camera/image_raw
         compressed:    roslaunch sk_tracking mediapipe.launch source:=topic:/camera/image_raw/compressed
                        (a robot's camera over Wi-Fi: the type, Image or CompressedImage, is the one
                        the master lists; compressed:NAME reads a CompressedImage whatever it lists)
         hands close-up: add solution:=hands  (Holistic finds hands only through the body)
         video time:    roslaunch sk_tracking mediapipe.launch source:=/path/clip.mp4 video_time:=true
                        (every frame processed, /clock from the frames; set /use_sim_time for
                        the other nodes, and sync_topics so the publisher waits for them)
         performance:   source:=performance:$(find sk_tracking)/config/demo_performance.yaml
         bag:           source:=bag:/path/run.bag[:TOPIC] video_time:=true
                        (a recorded image or H_Topic topic at its recorded times: a
                        video-time run's bag replays that run exactly; H_Topic is sent on
                        as recorded, without MediaPipe)
  -->
  <arg name="webcam" default="0" doc="camera index or /dev/videoN: the default source"/>
  <arg name="enable_right_hand" default="enable" doc="enable or disable: the right hand in every message"/>
  <arg name="enable_left_hand" default="enable" doc="enable or disable: the left hand in every message"/>
  <arg name="enable_pose" default="enable" doc="enable or disable: the body pose in every message"/>
  <arg name="enable_face_mesh" default="disable" doc="enable or disable: the 468-point face mesh (holistic only)"/>

  <arg name="source" default="$(arg webcam)" doc="camera index, /dev/videoN, video file, image or folder, topic:NAME (Image or CompressedImage), compressed:NAME, performance:FILE or bag:FILE[:TOPIC] (a recorded image or H_Topic topic; exact in video time)"/>
  <arg name="solution" default="holistic" doc="holistic, hands or pose"/>
  <arg name="topic" default="H_Topic" doc="Holistic landmark topic"/>
  <arg name="image_topic" default="annotated_image" doc="landmarks drawn on the frame (published when subscribed; as JPEG on IMAGE_TOPIC/compressed)"/>
  <arg name="rate_hz" default="0" doc="upper bound on frames per second, 0 for none"/>
  <arg name="realtime" default="true" doc="video files: pace at the video's frame rate (false: as fast as possible)"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="roi" default="none" doc="crop x,y,w,h in pixels before MediaPipe; none: the whole frame"/>
  <arg name="static_image_mode" default="false" doc="true for unrelated photos"/>
  <arg name="mirrored" default="false" doc="true when the input is a mirrored selfie image"/>
  <arg name="display" default="false" doc="show an OpenCV window"/>
  <arg name="name" default="none" doc="class label put in every message (recording); none: no label"/>
  <arg name="video_time" default="false" doc="replay a recorded source in video time: publish /clock, process every frame"/>
  <arg name="sync_topics" default="none" doc="video time: comma list of topics (any message with a Header) that must acknowledge each frame's stamp before the next; none: wait for nothing"/>
  <arg name="clock_sync_topics" default="none" doc="video time: topics that must reach each /clock before the frame's landmarks go out (the simulator's odom); none: wait for nothing"/>
  <arg name="sync_timeout_s" default="10.0" doc="video time: longest wall-clock wait for one acknowledgement"/>
  <!-- workers: MediaPipe processes fed frames in turn (frame i to worker i mod N), results in
       frame order. A camera's newest frame then waits for the first free worker instead of a
       whole inference; a replay overlaps the next frames' inference with the current frame's
       wait. Fixed here, never taken from the core count, so a replay takes the same path on
       every machine (each worker tracks its own frames: the count changes the landmarks slightly). -->
  <arg name="workers" default="1" doc="MediaPipe worker processes, 1-8 (1: in the node itself)"/>
  <!-- People in RViz: the skeleton markers and TF camera -> body_<id> (README, "People in RViz") -->
  <arg name="frame_id" default="camera" doc="frame of the messages for cameras, videos and folders (an image topic's own frame_id wins)"/>
  <arg name="publish_markers" default="true" doc="publish each person's skeleton as a MarkerArray on marker_topic"/>
  <arg name="marker_topic" default="skeleton" doc="visualization_msgs/MarkerArray of the skeletons (relative)"/>
  <arg name="publish_tf" default="true" doc="broadcast TF frame_id -> body_ID at each person's hips while they are seen"/>
  <arg name="body_id" default="b1" doc="the person's id: frame body_ID, marker namespace body_ID"/>
  <arg name="horizontal_fov_deg" default="60" doc="horizontal field of view (degrees) of the full input image, before any roi, when no calibration is given: the skeleton's distance scales with it"/>
  <arg name="camera_info_url" default="none" doc="calibration file (camera_calibration YAML; a path or file:///path) of the full input image: its intrinsics place the skeleton; none: a CameraInfo topic or horizontal_fov_deg"/>
  <arg name="camera_info_topic" default="none" doc="sensor_msgs/CameraInfo of the input images; none: beside a topic: source (its namespace + camera_info), else none"/>
  <arg name="camera_convention" default="auto" doc="axes of frame_id: body (x forward, z up), optical (z forward, y down), auto (optical for *_optical_frame)"/>
  <arg name="marker_lifetime_s" default="1.0" doc="seconds a skeleton stays without an update (0: until deleted)"/>
  <arg name="node_name" default="mediapipe" doc="node name (the original project's: mediapipe)"/>
  <arg name="required" default="false" doc="end the whole launch when the publisher ends"/>

  <param name="webcam" value="$(arg webcam)"/>
  <param name="enable_right_hand" value="$(arg enable_right_hand)"/>
  <param name="enable_left_hand" value="$(arg enable_left_hand)"/>
  <param name="enable_pose" value="$(arg enable_pose)"/>
  <param name="enable_face_mesh" value="$(arg enable_face_mesh)"/>

  <node pkg="sk_tracking" type="holistic_publisher.py" name="$(arg node_name)" output="screen"
        required="$(arg required)" clear_params="true">
    <param name="source" value="$(arg source)" type="str"/>
    <param name="solution" value="$(arg solution)"/>
    <param name="topic" value="$(arg topic)"/>
    <param name="image_topic" value="$(arg image_topic)"/>
    <param name="rate_hz" value="$(arg rate_hz)"/>
    <param name="realtime" value="$(arg realtime)"/>
    <param name="loop" value="$(arg loop)"/>
    <param name="roi" value="$(arg roi)" type="str" unless="$(eval roi in ('', 'none'))"/>
    <param name="static_image_mode" value="$(arg static_image_mode)"/>
    <param name="mirrored" value="$(arg mirrored)"/>
    <param name="display" value="$(arg display)"/>
    <param name="name" value="$(arg name)" type="str" unless="$(eval name in ('', 'none'))"/>
    <param name="video_time" value="$(arg video_time)"/>
    <param name="sync_topics" value="$(arg sync_topics)" type="str"
           unless="$(eval sync_topics in ('', 'none'))"/>
    <param name="clock_sync_topics" value="$(arg clock_sync_topics)" type="str"
           unless="$(eval clock_sync_topics in ('', 'none'))"/>
    <param name="sync_timeout_s" value="$(arg sync_timeout_s)"/>
    <param name="workers" value="$(arg workers)"/>
    <param name="frame_id" value="$(arg frame_id)" type="str"/>
    <param name="publish_markers" value="$(arg publish_markers)"/>
    <param name="marker_topic" value="$(arg marker_topic)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="body_id" value="$(arg body_id)" type="str"/>
    <param name="horizontal_fov_deg" value="$(arg horizontal_fov_deg)"/>
    <param name="camera_info_url" value="$(arg camera_info_url)" type="str" unless="$(eval camera_info_url in ('', 'none'))"/>
    <param name="camera_info_topic" value="$(arg camera_info_topic)" type="str"
           unless="$(eval camera_info_topic in ('', 'none'))"/>
    <param name="camera_convention" value="$(arg camera_convention)"/>
    <param name="marker_lifetime_s" value="$(arg marker_lifetime_s)"/>
  </node>
</launch>
