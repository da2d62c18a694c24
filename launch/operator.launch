<launch>
  <!-- The operator publisher: every person in view is tracked, only the one who claimed
       control (claim gesture held for claim_duration_s) reaches H_Topic. Nobody in
       control: H_Topic carries "nobody" and the robot stays stopped.

       Modes:
         camera:       roslaunch sk_tracking operator.launch webcam:=0
         video file:   roslaunch sk_tracking operator.launch source:=/path/clip.mp4 loop:=true
         image topic:  roslaunch sk_tracking operator.launch source:=topic:/camera/image_raw
         video time:   roslaunch sk_tracking operator.launch source:=/path/clip.mp4 video_time:=true
                       (every frame processed, /clock from the frames, /use_sim_time set; the
                       claim's hold and every timeout count video seconds, so the outcome does
                       not depend on the machine's speed; sync_topics to wait for consumers)
       Feed the detector and robot control as with mediapipe.launch (they read H_Topic).
  -->
  <arg name="webcam" default="0" doc="camera index or /dev/videoN, used when source is empty"/>
  <arg name="source" default="$(arg webcam)" doc="camera index, /dev/videoN, video file, image or folder, or topic:NAME"/>
  <arg name="loop" default="false" doc="video files and folders: start again at the end"/>
  <arg name="realtime" default="true" doc="video files: pace at the video's frame rate"/>
  <arg name="solution" default="holistic" doc="holistic or pose (the gestures need pose landmarks)"/>
  <arg name="topic" default="H_Topic" doc="the operator's landmarks (Holistic, operator_id set)"/>
  <arg name="image_topic" default="annotated_image" doc="frame with every tracked person and the operator drawn"/>
  <arg name="rate_hz" default="0" doc="upper bound on frames per second, 0 for none"/>
  <arg name="mirrored" default="false" doc="true when the input is a mirrored selfie image"/>
  <arg name="actions" default="$(find sk_tracking)/config/actions.yaml"
       doc="action map (the detector's); its operator: block names the claim and release gestures"/>
  <arg name="claim_gesture" default="from_actions"
       doc="from_actions: the action map's (both_hands_up without one); or one_hand_up, left_hand_up, right_hand_up, both_hands_up"/>
  <arg name="release_gesture" default="from_actions" doc="from_actions: the action map's (one_hand_up without one); or a gesture, or none (only leaving)"/>
  <arg name="claim_duration_s" default="1.0" doc="seconds the claim gesture must be held"/>
  <arg name="release_duration_s" default="1.0" doc="seconds the release gesture must be held"/>
  <arg name="lost_timeout_s" default="2.0" doc="the operator out of view this long loses control"/>
  <arg name="max_people" default="3" doc="people tracked at most (the nearest first)"/>
  <arg name="min_face_confidence" default="0.5" doc="lowest face detector score that counts as a person"/>
  <arg name="body_cue" default="true" doc="find people by their bodies too (the wheel's pose detector): keeps ids through profile views and short occlusions"/>
  <arg name="min_body_confidence" default="0.5" doc="lowest body detector score that counts"/>
  <arg name="video_time" default="false" doc="replay a recorded source in video time (see mediapipe.launch); sets /use_sim_time"/>
  <arg name="sync_topics" default="none" doc="video time: comma list of topics (any message with a Header) that must acknowledge each frame's stamp before the next; none: wait for nothing"/>
  <arg name="clock_sync_topics" default="none" doc="video time: topics that must reach each /clock before the frame's landmarks go out; none: wait for nothing"/>
  <arg name="sync_timeout_s" default="10.0" doc="video time: longest wall-clock wait for one acknowledgement"/>
  <arg name="people_topic" default="tracked_people" doc="TrackedPeople (sk_tracking's own): every tracked person, boxes, who holds control"/>
  <!-- REP 155 (ROS4HRI) bodies: BODIES_NS/tracked (ids), BODIES_NS/<id>/roi and /skeleton2d (README, "Operator control") -->
  <arg name="bodies_ns" default="humans/bodies" doc="namespace of the REP 155 body topics (relative: /humans/bodies at the root)"/>
  <arg name="body_topics_timeout_s" default="10.0" doc="a body gone this long loses its roi and skeleton2d publishers"/>
  <arg name="max_body_topics" default="20" doc="at most this many bodies keep their own publishers (the longest gone lose them first)"/>
  <arg name="operator_topic" default="operator" doc="std_msgs/String, latched: operator's id, empty for nobody"/>
  <!-- People in RViz: the skeleton markers and TF camera -> body_<id> (README, "People in RViz") -->
  <arg name="frame_id" default="camera" doc="frame of the messages for cameras, videos and folders (an image topic's own frame_id wins)"/>
  <arg name="publish_markers" default="true" doc="publish each person's skeleton as a MarkerArray on marker_topic"/>
  <arg name="marker_topic" default="skeleton" doc="visualization_msgs/MarkerArray of the skeletons (relative)"/>
  <arg name="publish_tf" default="true" doc="broadcast TF frame_id -> body_ID at each person's hips while they are seen"/>
  <arg name="horizontal_fov_deg" default="60" doc="horizontal field of view (degrees) of the full input image, before any roi, when no calibration is given: the skeleton's distance scales with it"/>
  <arg name="camera_info_url" default="none" doc="calibration file (camera_calibration YAML; a path or file:///path) of the full input image: its intrinsics place the skeleton; none: a CameraInfo topic or horizontal_fov_deg"/>
  <arg name="camera_info_topic" default="none" doc="sensor_msgs/CameraInfo of the input images; none: beside a topic: source (its namespace + camera_info), else none"/>
  <arg name="camera_convention" default="auto" doc="axes of frame_id: body (x forward, z up), optical (z forward, y down), auto (optical for *_optical_frame)"/>
  <arg name="marker_lifetime_s" default="1.0" doc="seconds a skeleton stays without an update (0: until deleted)"/>
  <arg name="node_name" default="mediapipe" doc="node name (the report's tools expect mediapipe)"/>
  <arg name="required" default="false" doc="end the whole launch when the publisher ends"/>

  <param name="webcam" value="$(arg webcam)"/>
  <!-- video time: every node of this launch follows the publisher's /clock; /use_sim_time
       is put back (deleted when it was not set) when the launch ends -->
  <include if="$(arg video_time)" file="$(find sk_tracking)/launch/sim_time.launch">
    <arg name="value" value="true"/>
  </include>

  <node pkg="sk_tracking" type="operator_publisher.py" name="$(arg node_name)" output="screen"
        required="$(arg required)" clear_params="true">
    <param name="source" value="$(arg source)" type="str"/>
    <param name="loop" value="$(arg loop)"/>
    <param name="realtime" value="$(arg realtime)"/>
    <param name="solution" value="$(arg solution)"/>
    <param name="topic" value="$(arg topic)"/>
    <param name="image_topic" value="$(arg image_topic)"/>
    <param name="rate_hz" value="$(arg rate_hz)"/>
    <param name="mirrored" value="$(arg mirrored)"/>
    <param name="actions" value="$(arg actions)"/>
    <param name="claim_gesture" value="$(eval '' if claim_gesture == 'from_actions' else claim_gesture)" type="str"/>
    <param name="release_gesture" value="$(eval '' if release_gesture == 'from_actions' else release_gesture)" type="str"/>
    <param name="claim_duration_s" value="$(arg claim_duration_s)"/>
    <param name="release_duration_s" value="$(arg release_duration_s)"/>
    <param name="lost_timeout_s" value="$(arg lost_timeout_s)"/>
    <param name="max_people" value="$(arg max_people)"/>
    <param name="min_face_confidence" value="$(arg min_face_confidence)"/>
    <param name="body_cue" value="$(arg body_cue)"/>
    <param name="min_body_confidence" value="$(arg min_body_confidence)"/>
    <param name="video_time" value="$(arg video_time)"/>
    <param name="sync_topics" value="$(arg sync_topics)" type="str"
           unless="$(eval sync_topics in ('', 'none'))"/>
    <param name="clock_sync_topics" value="$(arg clock_sync_topics)" type="str"
           unless="$(eval clock_sync_topics in ('', 'none'))"/>
    <param name="sync_timeout_s" value="$(arg sync_timeout_s)"/>
    <param name="people_topic" value="$(arg people_topic)"/>
    <param name="bodies_ns" value="$(arg bodies_ns)"/>
    <param name="body_topics_timeout_s" value="$(arg body_topics_timeout_s)"/>
    <param name="max_body_topics" value="$(arg max_body_topics)"/>
    <param name="operator_topic" value="$(arg operator_topic)"/>
    <param name="frame_id" value="$(arg frame_id)" type="str"/>
    <param name="publish_markers" value="$(arg publish_markers)"/>
    <param name="marker_topic" value="$(arg marker_topic)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="horizontal_fov_deg" value="$(arg horizontal_fov_deg)"/>
    <param name="camera_info_url" value="$(arg camera_info_url)" type="str" unless="$(eval camera_info_url in ('', 'none'))"/>
    <param name="camera_info_topic" value="$(arg camera_info_topic)" type="str"
           unless="$(eval camera_info_topic in ('', 'none'))"/>
    <param name="camera_convention" value="$(arg camera_convention)"/>
    <param name="marker_lifetime_s" value="$(arg marker_lifetime_s)"/>
  </node>
</launch>
