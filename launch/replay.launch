<launch>
  <!-- Replaying a recorded bag of landmarks (H_Topic) with rosbag play and its clock
       option: the detector, robot control and the simulator following the bag's /clock,
       every node with /use_sim_time. Start this, then play the bag (the command line is in
       the README, "Replaying a bag"; an XML comment cannot hold its double dashes):
         roslaunch sk_tracking replay.launch model:=demo data_dir:=/path/data
       Playing the bag again without restarting: the simulator resets to its start when
       /clock goes back, and the base drives again. rosbag play paces the frames on the
       wall clock, so the path is close to the recorded run's, not the same; for the exact
       replay (each frame waited for) the publisher's bag: source in video time is the way.
       Every frame reaches the detector: its H_Topic queue (and robot control's gesture
       queue) is a replay's, 100 frames, under /use_sim_time. -->
  <arg name="model" doc="bundle name in data_dir/models, or a path"/>
  <arg name="data_dir" default="~/.ros/sk_tracking" doc="where models (data_dir/models) live"/>
  <arg name="allow_outside_data_dir" default="false" doc="load a model from outside data_dir (it can run code)"/>
  <arg name="actions" default="$(find sk_tracking)/config/demo_actions.yaml" doc="class -> action map"/>
  <arg name="robot" default="$(find sk_tracking)/config/robots/demo_husky.yaml" doc="robot control parameters (speeds, limits, topics)"/>
  <arg name="threshold" default="0.7" doc="minimum class probability (the detector's threshold)"/>
  <arg name="smoothing_frames" default="2" doc="consecutive frames a class must hold before it is published"/>
  <arg name="holistic_topic" default="H_Topic" doc="the bag's landmarks (sk_tracking/Holistic)"/>
  <arg name="queue_size" default="none" doc="the detector's H_Topic and robot control's gesture queues (1-1000); none: the nodes' replay default, 100"/>
  <arg name="arm" default="false" doc="simulate the xarm6 beside the Husky"/>
  <arg name="rviz" default="false" doc="open RViz on the simulated base (robot model, TF, path)"/>

  <!-- sim.launch sets it too (follow_clock); set here so no node of this file can start on the
       wall clock, and put back (deleted when it was not set) when the launch ends -->
  <include file="$(find sk_tracking)/launch/sim_time.launch">
    <arg name="value" value="true"/>
  </include>

  <include file="$(find sk_tracking)/launch/detector.launch">
    <arg name="model" value="$(arg model)"/>
    <arg name="data_dir" value="$(arg data_dir)"/>
    <arg name="allow_outside_data_dir" value="$(arg allow_outside_data_dir)"/>
    <arg name="actions" value="$(arg actions)"/>
    <arg name="threshold" value="$(arg threshold)"/>
    <arg name="smoothing_frames" value="$(arg smoothing_frames)"/>
    <arg name="holistic_topic" value="$(arg holistic_topic)"/>
    <arg name="queue_size" value="$(arg queue_size)"/>
  </include>

  <include file="$(find sk_tracking)/launch/robot_control.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="queue_size" value="$(arg queue_size)"/>
  </include>

  <include file="$(find sk_tracking)/launch/sim.launch">
    <arg name="follow_clock" value="true"/>
    <arg name="arm" value="$(arg arm)"/>
    <arg name="rviz" value="$(arg rviz)"/>
  </include>
</launch>
