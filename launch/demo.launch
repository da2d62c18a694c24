<launch>
  <!-- The main job end to end on a simulated robot: publisher -> detector -> robot control
       -> PyBullet Husky, with a monitor that writes what happened (summary, path plot,
       annotated frames) to out_dir and ends the launch when the input is over (as Ctrl-C
       would: no death banner, exit 0).
       `make demo` records and trains the model first (tools/demo.sh), then plays the
       performance (config/demo_performance.yaml: spans of the video's real frames) here.

       Video time (video_time:=true, make demo's default): every frame is processed and
       ROS time is the video's time. The publisher publishes /clock from the frames and
       waits, frame by frame, for the simulator to reach each time (odom), for the
       simulator to take robot control's command for the frame (robot control's ~acted,
       TwistStamped, acknowledged on /simulator/commanded) and for the monitor to record
       it; every node runs with use_sim_time and the simulator steps its physics to
       /clock. A slow machine takes longer but drives the same path. Cameras (source:=0) run in wall-clock time:
       video_time:=false.
         roslaunch sk_tracking demo.launch model:=/path/demo.skbundle data_dir:=/path/data
         roslaunch sk_tracking demo.launch model:=demo source:=0 video_time:=false
       rviz:=true opens RViz on the run (launch/rviz.launch, rviz/sk_tracking.rviz): the
       Husky, TF, its path, the skeleton seen by the camera and the annotated image.
       bag:=true records the run's landmarks and odometry into DATA_DIR/BAG_NAME_<date>.bag
       (scripts/bag_recorder.py). In video time the recorder is in the lockstep: the
       publisher waits for it before the first frame and at every frame, so the bag holds
       the whole run, and source:=bag:THAT.bag replays it to the same path:
         roslaunch sk_tracking demo.launch model:=demo bag:=true
         roslaunch sk_tracking demo.launch model:=demo source:=bag:$HOME/.ros/sk_tracking/demo_run_DATE.bag
       (wall-clock time: rosbag record, which may miss the first frames). -->
  <arg name="performance" default="$(find sk_tracking)/config/demo_performance.yaml" doc="performance file: spans of a video's real frames, played as the input"/>
  <arg name="source" default="performance:$(arg performance)" doc="the input: performance:FILE, or a camera index, video, folder, topic:NAME or bag:FILE[:TOPIC] (a recorded run, replayed exactly in video time)"/>
  <arg name="roi" default="none" doc="crop x,y,w,h after the source's own (the performance crops to the person itself); none: no further crop"/>
  <arg name="video_time" default="true" doc="false for a camera (wall-clock time)"/>
  <arg name="camera_info_url" default="none" doc="calibration file of the camera (camera_calibration YAML) for the skeleton in RViz; none: 60 degrees across the video's full width"/>
  <arg name="solution" default="pose" doc="holistic, hands or pose (as the model was trained)"/>
  <arg name="model" doc="bundle name in data_dir/models, or a path"/>
  <arg name="data_dir" default="~/.ros/sk_tracking" doc="where models (data_dir/models) live"/>
  <arg name="allow_outside_data_dir" default="false" doc="load a model from outside data_dir (it can run code)"/>
  <arg name="actions" default="$(find sk_tracking)/config/demo_actions.yaml" doc="class -> action map"/>
  <arg name="robot" default="$(find sk_tracking)/config/robots/demo_husky.yaml" doc="robot config (speeds, limits, topics), read strictly by robot control and the monitor"/>
  <arg name="smoothing_frames" default="2" doc="consecutive frames a class must hold before it is published"/>
  <arg name="out_dir" default="demo_results" doc="where the summary, path plot and annotated frames go (relative: to ROS_HOME)"/>
  <arg name="max_duration_s" default="300" doc="the run ends after this many wall-clock seconds at the latest (inf: no limit; it still ends when landmarks stop)"/>
  <arg name="sync_timeout_s" default="10.0" doc="video time: longest wait for one node's acknowledgement"/>
  <!-- Two MediaPipe workers: the next frame's landmarks are found while the chain acts on this
       one. Fixed here (not the machine's core count): the run, and run_log.json, are the same
       on every machine. -->
  <arg name="workers" default="2" doc="the publisher's MediaPipe worker processes, 1-8"/>
  <arg name="train_report" default="none" doc="train --report-json of the model, for the summary (none: not reported)"/>
  <arg name="held_back" default="none" doc="evaluate --json of the model on frames held back from training, for the summary (none: not reported)"/>
  <arg name="rviz" default="false" doc="open RViz on the run (robot model, TF, path, skeleton, annotated image)"/>
  <arg name="bag" default="false" doc="record H_Topic and odom into DATA_DIR/BAG_NAME_date.bag (in video time: every frame, the recorder in the lockstep)"/>
  <arg name="bag_name" default="demo_run" doc="the recorded bag's name before its date"/>
  <arg name="bag_dir" default="$(arg data_dir)" doc="where the recorded bag goes"/>
  <!-- video time and a bag: the recorder acknowledges every frame too -->
  <arg name="recorder_in_lockstep" value="$(eval str(bag).lower() == 'true' and str(video_time).lower() == 'true')"/>
  <arg name="lockstep_topics" value="$(eval '/simulator/commanded,/demo_monitor/seen' + (',/bag_recorder/recorded' if recorder_in_lockstep else ''))"/>

  <include file="$(find sk_tracking)/launch/detect.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="roi" value="$(arg roi)" unless="$(eval roi in ('', 'none'))"/>
    <arg name="camera_info_url" value="$(arg camera_info_url)"/>
    <arg name="solution" value="$(arg solution)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="data_dir" value="$(arg data_dir)"/>
    <arg name="allow_outside_data_dir" value="$(arg allow_outside_data_dir)"/>
    <arg name="actions" value="$(arg actions)"/>
    <arg name="robot" value="$(arg robot)"/>
    <arg name="smoothing_frames" value="$(arg smoothing_frames)"/>
    <arg name="video_time" value="$(arg video_time)"/>
    <arg name="clock_sync_topics" value="odom"/>
    <arg name="sync_topics" value="$(arg lockstep_topics)"/>
    <arg name="sync_timeout_s" value="$(arg sync_timeout_s)"/>
    <arg name="workers" value="$(arg workers)"/>
  </include>

  <include file="$(find sk_tracking)/launch/sim.launch">
    <arg name="arm" value="false"/>
    <arg name="follow_clock" value="$(arg video_time)"/>
    <arg name="wait_for_command" value="$(arg video_time)"/>
    <arg name="stamped_cmd_topic" value="/robot_control/acted" if="$(arg video_time)"/>
  </include>

  <!-- the camera frame (the skeleton's) stands where rviz.launch's camera_* args put it -->
  <include if="$(arg rviz)" file="$(find sk_tracking)/launch/rviz.launch">
    <arg name="camera" value="true"/>
  </include>

  <node pkg="sk_tracking" type="demo_monitor.py" name="demo_monitor" output="screen" clear_params="true">
    <!-- its end is the run's normal end: it ends the launch as Ctrl-C would (no REQUIRED-process
         death banner, roslaunch exits 0) -->
    <param name="end_launch" value="true"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="max_duration_s" value="$(arg max_duration_s)"/>
    <!-- the publisher's start-up probes are stamped before its first frame (1.0 s) -->
    <param name="ignore_before_s" value="1.0" if="$(arg video_time)"/>
    <!-- the run ends when the publisher has gone; a longer silence (a stalled node) ends it too -->
    <param name="idle_end_s" value="$(eval 3 * float(sync_timeout_s))" if="$(arg video_time)"/>
    <param name="performance" value="$(arg performance)" if="$(eval str(source).startswith('performance:'))"/>
    <param name="actions" value="$(arg actions)"/>
    <param name="train_report" value="$(arg train_report)" unless="$(eval train_report in ('', 'none'))"/>
    <param name="held_back" value="$(arg held_back)" unless="$(eval held_back in ('', 'none'))"/>
    <param name="robot_config" value="$(arg robot)" type="str"/>
  </node>

  <node if="$(arg bag)" pkg="sk_tracking" type="bag_recorder.py" name="bag_recorder" output="screen"
        clear_params="true" args="$(eval ('--video-time ' if recorder_in_lockstep else '') + bag_dir + ' ' + bag_name + ' H_Topic odom')"/>
</launch>
