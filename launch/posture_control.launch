<launch>
  <!-- Posture control: raised limbs -> Gesture on `gesture`; robot_control (issue 5) turns it into Twist.
       Start a holistic publisher (pose solution is enough) beside it, or set with_publisher. -->
  <arg name="holistic_topic" default="H_Topic" />
  <arg name="gesture_topic" default="gesture" />
  <arg name="hold_frames" default="3" />
  <node pkg="sk_tracking" type="posture_control.py" name="posture_control" output="screen">
    <remap from="H_Topic" to="$(arg holistic_topic)" />
    <remap from="gesture" to="$(arg gesture_topic)" />
    <param name="hold_frames" value="$(arg hold_frames)" />
    <param name="arm_ratio_max" value="1.0" />
    <param name="leg_ratio_max" value="2.0" />
  </node>
</launch>
