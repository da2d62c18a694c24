<launch>
  <!-- The video-time chain of the video_time rostests, for test_bag_replay.py: the
       publisher (any source: a performance, or bag:FILE of a recorded run) -> a gesture
       rule -> robot control -> the simulator following /clock, each frame in lockstep.
       The launch ends when the publisher does (its source is over).
       record_dir:=DIR records H_Topic and odom into DIR/run_<date>.bag with the package's
       recorder inside the lockstep (bag_recorder.py - -video-time): the publisher waits for
       it before frame 0 and at every frame, so the bag holds the whole run, even when the
       recorder comes up late (recorder_delay_s: it starts that many seconds after the chain;
       without the lockstep it then misses the run's start). -->
  <arg name="source" doc="the publisher's source: performance:FILE or bag:FILE[:TOPIC]"/>
  <arg name="record_dir" default="none" doc="where the run's bag goes (none: no bag)"/>
  <arg name="recorder_delay_s" default="0" doc="wall seconds the recorder starts after the chain"/>
  <arg name="clock_start_s" default="1.0" doc="the video clock's first frame (a bag keeps its recorded times instead)"/>
  <!-- A gesture node slow by a random 0-100 ms per frame: in video time that changes no path
       (video_time_lockstep.test), which the replays then show on every run. -->
  <arg name="max_delay_s" default="0.1" doc="the gesture node's longest random delay per frame, s"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="sk_tracking" type="holistic_publisher.py" name="mediapipe" output="log" required="true"
        clear_params="true">
    <param name="source" value="$(arg source)"/>
    <param name="solution" value="pose"/>
    <param name="video_time" value="true"/>
    <param name="clock_sync_topics" value="odom"/>
    <param name="sync_topics" value="/simulator/commanded" if="$(eval record_dir == 'none')"/>
    <param name="sync_topics" value="/simulator/commanded,/bag_recorder/recorded" unless="$(eval record_dir == 'none')"/>
    <param name="sync_timeout_s" value="30"/>
    <param name="clock_start_s" value="$(arg clock_start_s)"/>
  </node>
  <node pkg="sk_tracking" type="lockstep_gesture_node.py" name="lockstep_gesture" output="log" clear_params="true">
    <param name="max_delay_s" value="$(arg max_delay_s)"/>
  </node>
  <node pkg="sk_tracking" type="robot_control.py" name="robot_control" output="log" clear_params="true">
    <rosparam command="load" file="$(find sk_tracking)/config/robots/demo_husky.yaml"/>
  </node>
  <node pkg="sk_tracking" type="simulator.py" name="simulator" output="log" clear_params="true">
    <param name="arm" value="false"/>
    <param name="follow_clock" value="true"/>
    <param name="wait_for_command" value="true"/>
    <param name="stamped_cmd_topic" value="/robot_control/acted"/>
  </node>
  <node unless="$(eval record_dir == 'none')" pkg="sk_tracking" type="bag_recorder.py" name="bag_recorder"
        output="log" clear_params="true" args="--video-time $(arg record_dir) run H_Topic odom"
        launch-prefix="bash -c 'sleep $(arg recorder_delay_s); exec &quot;$0&quot; &quot;$@&quot;'"/>
</launch>
