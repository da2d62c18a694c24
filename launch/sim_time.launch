<launch>
  <!-- /use_sim_time for the launch that includes this one, put back when that launch ends.
       roslaunch sets every parameter before the first node starts, so what the master held
       before is read while roslaunch reads this file (the command parameter below runs
       then) and a small node of the launch (scripts/sim_time_restore.py, an anonymous name
       so two launches never clash) puts it back on its shutdown: the launch's normal end
       (launch_end: demo.launch's monitor, record, train) and Ctrl-C alike. A parameter
       that was not set is deleted again, so the next rostopic echo does not wait for a
       /clock that never comes. Included by detect.launch, operator.launch, replay.launch and sim.launch
       (which every video-time launch includes):
         <include file="$(find sk_tracking)/launch/sim_time.launch"><arg name="value" value="true"/></include> -->
  <arg name="value" default="true" doc="what /use_sim_time holds while the launch runs (true: every node follows /clock)"/>

  <param name="/use_sim_time" value="$(arg value)"/>
  <node pkg="sk_tracking" type="sim_time_restore.py" name="$(anon sim_time_restore)" clear_params="true">
    <param name="value" value="$(arg value)"/>
    <param name="previous" type="str" command="rosrun sk_tracking sim_time_restore.py --previous"/>
  </node>
</launch>
