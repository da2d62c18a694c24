<launch>
  <!-- The pose classifier: Holistic landmarks on H_Topic in, sk_tracking/Gesture on gesture out.
       Start the holistic publisher (mediapipe.launch) beside it. With image_topic set
       (e.g. annotated_image, the publisher's overlay), the CLASS/PROB box is published on
       gesture_image. -->
  <arg name="model" doc="bundle name in data_dir/models (python -m sk_tracking models list), or a path"/>
  <arg name="data_dir" default="~/.ros/sk_tracking" doc="where models are looked up"/>
  <arg name="allow_outside_data_dir" default="false" doc="load a model from outside data_dir (it can run code)"/>
  <arg name="threshold" default="0.7" doc="minimum probability of every class not in thresholds"/>
  <arg name="thresholds" default="{}" doc="per-class minimum probability, e.g. {RIGHT: 0.6}"/>
  <arg name="smoothing_frames" default="1" doc="consecutive frames a class must hold before it is published"/>
  <arg name="actions" default="$(find sk_tracking)/config/actions.yaml" doc="class -> action YAML; '' for none"/>
  <arg name="image_topic" default="none" doc="image to draw the CLASS/PROB box on (e.g. annotated_image); none: no overlay"/>
  <arg name="holistic_topic" default="H_Topic" doc="landmarks in (sk_tracking/Holistic)"/>
  <arg name="gesture_topic" default="gesture" doc="sk_tracking/Gesture out"/>
  <arg name="overlay_topic" default="gesture_image" doc="the image with the CLASS/PROB box"/>
  <arg name="queue_size" default="none" doc="H_Topic's subscriber queue, frames (1-1000); none: 1 live (the newest frame wins), 100 under /use_sim_time (a replay: every frame)"/>

  <node pkg="sk_tracking" type="detector.py" name="detector" output="screen" required="true" clear_params="true">
    <param name="model" value="$(arg model)"/>
    <param name="data_dir" value="$(arg data_dir)"/>
    <param name="allow_outside_data_dir" value="$(arg allow_outside_data_dir)"/>
    <param name="threshold" value="$(arg threshold)"/>
    <rosparam param="thresholds" subst_value="true">$(arg thresholds)</rosparam>
    <param name="smoothing_frames" value="$(arg smoothing_frames)"/>
    <param name="actions" value="$(arg actions)"/>
    <param name="image_topic" value="$(arg image_topic)" unless="$(eval image_topic in ('', 'none'))"/>
    <param name="queue_size" value="$(arg queue_size)" unless="$(eval str(queue_size) in ('', 'none'))"/>
    <remap from="H_Topic" to="$(arg holistic_topic)"/>
    <remap from="gesture" to="$(arg gesture_topic)"/>
    <remap from="gesture_image" to="$(arg overlay_topic)"/>
  </node>
</launch>
