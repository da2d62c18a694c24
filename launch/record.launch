<launch>
  <!-- Record a labelled landmark dataset without a keyboard.

       The publisher labels frames class by class: a countdown, samples_per_class
       labelled frames, the next class's countdown, ... and ends when every class is
       done. Its exit ends this launch as Ctrl-C would (the listener watches for it,
       end_launch_after), so a normal end is no "REQUIRED process has died" banner and
       roslaunch exits 0; the listener then writes out every row it received. Progress is in the log and on the annotated_image topic.

         camera:      roslaunch sk_tracking record.launch project:=demo classes:=GO,STOP
         video file:  roslaunch sk_tracking record.launch source:=/path/clip.mp4 classes:=UP,DOWN
         with a bag:  roslaunch sk_tracking record.launch classes:=GO,STOP bag:=true
                      (H_Topic also goes to DATA_DIR/PROJECT_<date>.bag; the record
                      subcommand reads it back later, relabelled by a LABELS.csv if wanted)

       Files: DATA_DIR/PROJECT.csv and PROJECT.json (see HACKING.md, "Dataset files").
       The original project's interactive prompts are an option of the record subcommand
       only: nothing started by a launch file reads the keyboard.
  -->
  <arg name="project" default="demo" doc="project name: DATA_DIR/PROJECT.csv"/>
  <arg name="classes" default="GO,STOP" doc="comma list of classes, recorded in this order"/>
  <arg name="samples_per_class" default="100" doc="labelled frames per class"/>
  <arg name="countdown" default="3" doc="seconds to take the position before each class"/>
  <arg name="source" default="0" doc="camera index, /dev/videoN, video file, image folder or topic:NAME"/>
  <arg name="data_dir" default="$(env HOME)/.ros/sk_tracking" doc="where the CSV, metadata and bag go"/>
  <arg name="bag" default="false" doc="true: also record H_Topic to a rosbag in DATA_DIR"/>
  <arg name="solution" default="holistic" doc="holistic, hands or pose"/>
  <arg name="parts" default="right_hand,left_hand,pose" doc="parts in every row (the CSV layout)"/>
  <arg name="required_parts" default="none" doc="comma list: frames missing one of these parts are not written; none: keep every frame"/>
  <arg name="realtime" default="true" doc="video files: pace at the video's frame rate"/>
  <arg name="mirrored" default="false" doc="true when the input is a mirrored selfie image"/>
  <arg name="display" default="false" doc="show an OpenCV window with the progress"/>
  <arg name="allow_outside_data_dir" default="false" doc="true: the listener may follow a project CSV symlinked out of DATA_DIR"/>
  <arg name="required" default="true" doc="end the launch when the publisher ends (schedule done or failed)"/>

  <node pkg="sk_tracking" type="holistic_publisher.py" name="mediapipe" output="screen" clear_params="true">
    <param name="source" value="$(arg source)" type="str"/>
    <param name="solution" value="$(arg solution)"/>
    <param name="parts" value="$(arg parts)"/>
    <param name="realtime" value="$(arg realtime)"/>
    <param name="mirrored" value="$(arg mirrored)"/>
    <param name="display" value="$(arg display)"/>
    <param name="classes" value="$(arg classes)" type="str"/>
    <param name="samples_per_class" value="$(arg samples_per_class)"/>
    <param name="countdown" value="$(arg countdown)"/>
  </node>

  <node pkg="sk_tracking" type="listener.py" name="listener" output="screen" clear_params="true">
    <param name="end_launch_after" value="mediapipe" if="$(arg required)"/>
    <param name="data_dir" value="$(arg data_dir)"/>
    <param name="allow_outside_data_dir" value="$(arg allow_outside_data_dir)"/>
    <param name="project" value="$(arg project)" type="str"/>
    <param name="required_parts" value="$(arg required_parts)" type="str"
           unless="$(eval required_parts in ('', 'none'))"/>
    <param name="source_name" value="$(arg source)" type="str"/>
  </node>

  <!-- Debian's rosbag recorder behind the package's path check (scripts/bag_recorder.py):
       a project name that would put the bag outside DATA_DIR is refused with exit 2
       before anything is written; -o adds the date so sessions never overwrite. -->
  <node if="$(arg bag)" pkg="sk_tracking" type="bag_recorder.py" name="bag_recorder" output="screen"
        clear_params="true" args="$(arg data_dir) $(arg project) H_Topic"/>
</launch>
