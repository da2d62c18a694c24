<launch>
  <!-- Trains the report's four pipelines on a recorded dataset CSV, keeps the best as
       data_dir/models/NAME.skbundle (with a confusion-matrix PNG beside it) and exits. -->
  <arg name="csv" doc="dataset CSV; a relative path is taken in data_dir (e.g. demo.csv)"/>
  <arg name="data_dir" default="~/.ros/sk_tracking"/>
  <arg name="out" default="" doc="bundle path; '' for data_dir/models/CSV_NAME.skbundle"/>
  <arg name="parts" default="" doc="parts of a CSV without metadata, e.g. right_hand"/>
  <arg name="report_json" default="" doc="also write the accuracies as JSON here"/>
  <arg name="confusion_png" default="" doc="confusion-matrix PNG; '' for beside the bundle, none for no PNG"/>
  <arg name="allow_outside_data_dir" default="false"
       doc="write out, report_json and confusion_png outside data_dir (otherwise refused, exit 2)"/>
  <arg name="algorithms" default="lr,rc,rf,gb"/>
  <arg name="features" default="normalised" doc="normalised or raw"/>
  <arg name="test_size" default="0.3"/>
  <arg name="random_state" default="1234"/>
  <arg name="split" default="auto" doc="auto, grouped (by recording source), stratified or random"/>
  <arg name="cv_folds" default="0" doc="0 for none, else K-fold cross-validation"/>

  <node pkg="sk_tracking" type="trainer.py" name="trainer" output="screen" required="true">
    <param name="csv" value="$(arg csv)"/>
    <param name="data_dir" value="$(arg data_dir)"/>
    <param name="out" value="$(arg out)"/>
    <param name="parts" value="$(arg parts)"/>
    <param name="report_json" value="$(arg report_json)"/>
    <param name="confusion_png" value="$(arg confusion_png)"/>
    <param name="allow_outside_data_dir" value="$(arg allow_outside_data_dir)"/>
    <param name="algorithms" value="$(arg algorithms)"/>
    <param name="features" value="$(arg features)"/>
    <param name="test_size" value="$(arg test_size)"/>
    <param name="random_state" value="$(arg random_state)"/>
    <param name="split" value="$(arg split)"/>
    <param name="cv_folds" value="$(arg cv_folds)"/>
  </node>
</launch>
