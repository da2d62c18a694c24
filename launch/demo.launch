<launch>
  <!-- The main job end to end on a simulated robot: publisher -> detector -> robot control
       -> PyBullet Husky, with a monitor that writes what happened (summary, path plot,
       annotated frames) to out_dir and ends the launch when the video is over.
       `make demo` records and trains the model first (tools/demo.sh); by hand:
         roslaunch sk_tracking demo.launch model:=/path/demo.skbundle data_dir:=/path/data source:=clip.mp4 -->
  <arg name="source" default="$(find sk_tracking)/.cache/media/sports2d_demo.mp4"/>
  <arg name="roi" default="350,0,650,500" doc="the demo video's jumping person"/>
  <arg name="solution" default="pose"/>
  <arg name="model"/>
  <arg name="data_dir" default="~/.ros/sk_tracking"/>
  <arg name="allow_outside_data_dir" default="false"/>
  <arg name="actions" default="$(find sk_tracking)/config/demo_actions.yaml"/>
  <arg name="robot" default="$(find sk_tracking)/config/robots/demo_husky.yaml"/>
  <arg name="smoothing_frames" default="2"/>
  <arg name="out_dir" default="demo_results"/>
  <arg name="max_duration_s" default="300"/>

  <include file="$(find sk_tracking)/launch/detect.launch">
    <arg name="source" value="$(arg source)"/>
    <arg name="roi" value="$(arg roi)"/>
    <arg name="solution" value="$(arg solution)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="data_dir" value="$(arg data_dir)"/>
    <arg name="allow_outside_data_dir" value="$(arg allow_outside_data_dir)"/>
    <arg name="actions" value="$(arg actions)"/>
    <arg name="robot" value="$(arg robot)"/>
    <arg name="smoothing_frames" value="$(arg smoothing_frames)"/>
  </include>

  <include file="$(find sk_tracking)/launch/sim.launch">
    <arg name="arm" value="false"/>
  </include>

  <node pkg="sk_tracking" type="demo_monitor.py" name="demo_monitor" output="screen" required="true">
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="max_duration_s" value="$(arg max_duration_s)"/>
  </node>
</launch>
