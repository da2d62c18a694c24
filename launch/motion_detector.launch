<launch>
  <!-- Motion gestures (swipes, circles): Holistic landmarks on H_Topic in, one
       sk_tracking/Gesture per performed motion on gesture out, with the action from the
       motion action map. Start the holistic publisher (mediapipe.launch) beside it and
       robot control (robot_control.launch) or the drone to act on the gestures.
       Train the model with: python -m sk_tracking augment ... ; python -m sk_tracking train-motion ... -->
  <arg name="model" doc="motion bundle name in data_dir/models, or a path"/>
  <arg name="data_dir" default="~/.ros/sk_tracking" doc="where models are looked up"/>
  <arg name="allow_outside_data_dir" default="false" doc="load a model from outside data_dir (it can run code)"/>
  <arg name="actions" default="$(find sk_tracking)/config/motion_actions.yaml" doc="motion -> action YAML; '' for none"/>
  <arg name="hand" default="any" doc="any (right first), right_hand or left_hand"/>
  <arg name="threshold" default="0.8" doc="lowest motion probability that can fire"/>
  <arg name="peak_frames" default="3" doc="frames without a higher candidate that confirm a peak"/>
  <arg name="refractory_s" default="1.0" doc="seconds after a fire during which nothing fires"/>
  <arg name="settle_s" default="0.3" doc="seconds the hand must rest before the next motion can fire"/>
  <arg name="settle_speed_palms_per_s" default="1.5" doc="resting speed, palm lengths per second"/>
  <arg name="peak_speed_palms_per_s" default="4.0" doc="speed under which a stroke is ending"/>
  <arg name="holistic_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="gesture_topic" default="gesture" doc="sk_tracking/Gesture out, one per performed motion"/>

  <node pkg="sk_tracking" type="motion_detector.py" name="motion_detector" output="screen" required="true"
        clear_params="true">
    <param name="model" value="$(arg model)"/>
    <param name="data_dir" value="$(arg data_dir)"/>
    <param name="allow_outside_data_dir" value="$(arg allow_outside_data_dir)"/>
    <param name="actions" value="$(arg actions)"/>
    <param name="hand" value="$(arg hand)"/>
    <param name="threshold" value="$(arg threshold)"/>
    <param name="peak_frames" value="$(arg peak_frames)"/>
    <param name="refractory_s" value="$(arg refractory_s)"/>
    <param name="settle_s" value="$(arg settle_s)"/>
    <param name="settle_speed_palms_per_s" value="$(arg settle_speed_palms_per_s)"/>
    <param name="peak_speed_palms_per_s" value="$(arg peak_speed_palms_per_s)"/>
    <remap from="H_Topic" to="$(arg holistic_topic)"/>
    <remap from="gesture" to="$(arg gesture_topic)"/>
  </node>
</launch>
