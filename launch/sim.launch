<launch>
  <!-- The PyBullet simulator alone (headless): the Husky follows Twist on cmd_vel_topic and
       publishes nav_msgs/Odometry on odom; the xarm6 follows trajectory_msgs/JointTrajectory on
       arm/command and publishes joint_states.
       Real time by default; for fast tests: use_sim_time:=true real_time_factor:=4 (or 0 = max),
       which makes the simulator publish /clock.
       Video-time replays (demo.launch): follow_clock:=true; another node (the publisher)
       publishes /clock and the simulator steps its physics to each one.
       TF (REP 105): the simulator publishes odom_frame -> base_frame with its odometry and the
       arm's link_base in odom_frame (static); robot_state_publisher (robot_state_publisher:=true)
       adds the Husky's links from husky/robot_description and the arm's from
       xarm/robot_description, both pybullet_data's URDFs read at launch time
       (scripts/robot_description.py).
       rviz:=true opens RViz on it (launch/rviz.launch: robot model, TF, the base's path). -->
  <arg name="cmd_vel_topic" default="cmd_vel" doc="Twist the base follows"/>
  <arg name="arm_command_topic" default="arm/command" doc="JointTrajectory the arm follows"/>
  <arg name="odom_topic" default="odom" doc="nav_msgs/Odometry of the base"/>
  <arg name="joint_states_topic" default="joint_states" doc="sensor_msgs/JointState of the Husky's wheels and the arm (each robot's alone: husky/joint_states, xarm/joint_states)"/>
  <arg name="use_sim_time" default="false" doc="publish /clock and let every node use simulated time"/>
  <arg name="real_time_factor" default="1.0" doc="1 real time, 4 four times faster, 0 as fast as possible"/>
  <arg name="rate_hz" default="50.0" doc="odom and joint_states rate (simulated time)"/>
  <arg name="follow_clock" default="false" doc="step the physics to the /clock another node publishes (sets /use_sim_time)"/>
  <arg name="wait_for_command" default="false" doc="with follow_clock: acknowledge no /clock (publish no odom) until the command topic has a publisher"/>
  <arg name="stamped_cmd_topic" default="none" doc="with follow_clock: follow this TwistStamped topic (robot control's ~acted) instead of cmd_vel; none: cmd_vel"/>
  <arg name="cmd_timeout_s" default="0.5" doc="the base stops when cmd_vel is silent this long (at most 5 s)"/>
  <arg name="base" default="true" doc="simulate the Husky base"/>
  <arg name="arm" default="true" doc="simulate the xarm6 arm"/>
  <arg name="output" default="log" doc="the simulator's output: log or screen"/>
  <arg name="publish_tf" default="true" doc="publish odom_frame -> base_frame on /tf (and the arm's place on /tf_static)"/>
  <arg name="odom_frame" default="odom" doc="the odometry frame (odom's header.frame_id, the TF parent)"/>
  <arg name="base_frame" default="base_link" doc="the base's frame (odom's child_frame_id, the root link of robot_description)"/>
  <arg name="robot_state_publisher" default="true" doc="load husky/robot_description (base) and xarm/robot_description (arm) and publish their links with husky/robot_state_publisher and xarm/robot_state_publisher"/>
  <arg name="rviz" default="false" doc="open RViz (rviz/sk_tracking.rviz) with the base's path"/>

  <!-- /use_sim_time while this runs; put back (deleted when it was not set) when it ends -->
  <include file="$(find sk_tracking)/launch/sim_time.launch">
    <arg name="value" value="$(eval use_sim_time or follow_clock)"/>
  </include>
  <node pkg="sk_tracking" type="simulator.py" name="simulator" output="$(arg output)" clear_params="true">
    <param name="publish_clock" value="$(eval use_sim_time and not follow_clock)"/>
    <param name="follow_clock" value="$(arg follow_clock)"/>
    <param name="wait_for_command" value="$(arg wait_for_command)"/>
    <param name="stamped_cmd_topic" value="$(arg stamped_cmd_topic)" type="str"
           unless="$(eval stamped_cmd_topic in ('', 'none'))"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="rate_hz" value="$(arg rate_hz)"/>
    <param name="cmd_timeout_s" value="$(arg cmd_timeout_s)"/>
    <param name="base" value="$(arg base)"/>
    <param name="arm" value="$(arg arm)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="odom_frame" value="$(arg odom_frame)"/>
    <param name="base_frame" value="$(arg base_frame)"/>
    <remap from="cmd_vel" to="$(arg cmd_vel_topic)"/>
    <remap from="arm/command" to="$(arg arm_command_topic)"/>
    <remap from="odom" to="$(arg odom_topic)"/>
    <remap from="joint_states" to="$(arg joint_states_topic)"/>
  </node>

  <!-- Each robot in a namespace of its own (husky/, xarm/): its robot_description, its
       robot_state_publisher and its joint states alone (the simulator's husky/joint_states,
       xarm/joint_states), so another launch's robot (hand_follower.launch's pan_tilt/) starts
       beside them without replacing a description or killing a state publisher of the same
       name. The robots' link names differ, so their TF frames need no prefix. Links on /tf,
       fixed joints on /tf_static. -->
  <group if="$(arg robot_state_publisher)">
    <group if="$(arg base)" ns="husky">
      <param name="robot_description" command="rosrun sk_tracking robot_description.py husky --base-frame $(arg base_frame)"/>
      <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" clear_params="true"/>
    </group>
    <group if="$(arg arm)" ns="xarm">
      <param name="robot_description" command="rosrun sk_tracking robot_description.py xarm6"/>
      <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher" clear_params="true"/>
    </group>
  </group>

  <include if="$(arg rviz)" file="$(find sk_tracking)/launch/rviz.launch">
    <arg name="odom_topic" value="$(arg odom_topic)"/>
  </include>
</launch>
