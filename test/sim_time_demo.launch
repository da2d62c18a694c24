<launch>
  <!-- A demo-like run on a running master for test_sim_time_restore.py: sim.launch in
       simulated time (its simulator publishes /clock, /use_sim_time true while it runs)
       and demo.launch's monitor, which ends the launch as the demo's end does (end_launch:
       SIGINT to this roslaunch) after max_duration_s wall seconds. -->
  <arg name="out_dir" doc="where the monitor writes its summary"/>
  <arg name="max_duration_s" default="3" doc="wall seconds until the monitor ends the run"/>
  <arg name="use_sim_time" default="true" doc="sim.launch's: publish /clock, /use_sim_time true"/>
  <include file="$(find sk_tracking)/launch/sim.launch">
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="arm" value="false"/>
    <arg name="robot_state_publisher" value="false"/>
  </include>
  <node pkg="sk_tracking" type="demo_monitor.py" name="demo_monitor" output="screen" clear_params="true">
    <param name="end_launch" value="true"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="max_duration_s" value="$(arg max_duration_s)"/>
  </node>
</launch>
