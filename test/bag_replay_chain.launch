<launch>
  <!-- The video-time chain of the video_time rostests, for test_bag_replay.py: the
       publisher (any source: a performance, or bag:FILE of a recorded run) -> a gesture
       rule -> robot control -> the simulator following /clock, each frame in lockstep.
       The launch ends when the publisher does (its source is over). -->
  <arg name="source" doc="the publisher's source: performance:FILE or bag:FILE[:TOPIC]"/>
  <arg name="clock_start_s" default="1.0" doc="the video clock's first frame (a bag keeps its recorded times instead)"/>
  <!-- A gesture node slow by a random 0-100 ms per frame: in video time that changes no path
       (video_time_lockstep.test), and it gives rosbag record, which connects to the chain's
       publishers on its own time, the run's first second instead of a run over before it
       connected (a Holistic bag's replay, without MediaPipe, took under a second). -->
  <arg name="max_delay_s" default="0.1" doc="the gesture node's longest random delay per frame, s"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="sk_tracking" type="holistic_publisher.py" name="mediapipe" output="log" required="true"
        clear_params="true">
    <param name="source" value="$(arg source)"/>
    <param name="solution" value="pose"/>
    <param name="video_time" value="true"/>
    <param name="clock_sync_topics" value="odom"/>
    <param name="sync_topics" value="/simulator/commanded"/>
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
</launch>
