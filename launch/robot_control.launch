<launch>
  <!-- Robot control alone: sk_tracking/Gesture on `gesture` (from the detector or any demo)
       becomes geometry_msgs/Twist on every topic of cmd_vel_topics (robot config file).
       Zero Twist on gesture timeout, "nobody", STOP and shutdown. The robot YAML is read by
       robot control (a duplicate key, an anchor or an unknown key: exit 2 naming its line).
         roslaunch sk_tracking robot_control.launch robot:=$(rospack find sk_tracking)/config/robots/summit_xl_slow.yaml -->
  <arg name="robot" default="$(find sk_tracking)/config/robots/summit_xl.yaml" doc="robot control parameters (speeds, limits, topics)"/>
  <arg name="gesture_topic" default="gesture" doc="Gesture messages to act on"/>
  <arg name="node_name" default="robot_control" doc="node name (two robot controls side by side need two)"/>
  <arg name="output" default="screen" doc="screen or log"/>
  <arg name="queue_size" default="none" doc="the gesture subscriber's queue (1-1000); none: 10 live, 100 under /use_sim_time (a replay: every gesture)"/>

  <node pkg="sk_tracking" type="robot_control.py" name="$(arg node_name)" output="$(arg output)" clear_params="true">
    <!-- read by the node itself, strictly: roslaunch's <rosparam file> would let a key given
         twice in the file win silently -->
    <param name="robot_config" value="$(arg robot)" type="str"/>
    <param name="queue_size" value="$(arg queue_size)" unless="$(eval str(queue_size) in ('', 'none'))"/>
    <remap from="gesture" to="$(arg gesture_topic)"/>
  </node>
</launch>
