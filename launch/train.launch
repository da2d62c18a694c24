<launch>
  <!-- Trains the report's four pipelines on a recorded dataset CSV, keeps the best as
       data_dir/models/NAME.skbundle (with a confusion-matrix PNG beside it) and exits; its
       end (done, failed or refused) ends the launch as Ctrl-C would (the trainer's
       end_launch), so a normal end is not reported as a REQUIRED process death.
         roslaunch sk_tracking train.launch csv:=demo.csv -->
  <arg name="csv" doc="dataset CSV; a relative path is taken in data_dir (e.g. demo.csv)"/>
  <arg name="data_dir" default="~/.ros/sk_tracking" doc="where datasets and models live"/>
  <arg name="out" default="auto" doc="bundle path; auto: data_dir/models/CSV_NAME.skbundle"/>
  <arg name="parts" default="auto" doc="parts of a CSV without metadata, e.g. right_hand; auto: from its metadata"/>
  <arg name="report_json" default="none" doc="also write the accuracies as JSON at this path; none: no report"/>
  <arg name="confusion_png" default="auto" doc="confusion-matrix PNG path; auto: beside the bundle; none: no PNG"/>
  <arg name="allow_outside_data_dir" default="false"
       doc="write out, report_json and confusion_png outside data_dir (otherwise refused, exit 2)"/>
  <arg name="replace" default="false"
       doc="out may replace another model's bundle (otherwise only the bundle trained on this csv; refused, exit 2)"/>
  <arg name="algorithms" default="lr,rc,rf,gb" doc="comma list of lr, rc, rf, gb (the report's four pipelines)"/>
  <arg name="features" default="normalised" doc="normalised or raw"/>
  <arg name="test_size" default="0.3" doc="fraction of the rows held out for testing"/>
  <arg name="random_state" default="1234" doc="seed of the split and the models"/>
  <arg name="split" default="auto" doc="auto, grouped (by recording source), stratified or random"/>
  <arg name="cv_folds" default="0" doc="0 for none, else K-fold cross-validation"/>
  <arg name="selection" default="cheapest" doc="cheapest: the cheapest per frame of the models within one standard error of the best score; best: the best score"/>
  <arg name="drop_empty" default="false" doc="leave out rows in which nobody was found (false: such rows refuse the dataset, naming their lines)"/>

  <node pkg="sk_tracking" type="trainer.py" name="trainer" output="screen" clear_params="true">
    <param name="end_launch" value="true"/>
    <param name="csv" value="$(arg csv)"/>
    <param name="data_dir" value="$(arg data_dir)"/>
    <param name="out" value="$(arg out)" unless="$(eval out in ('', 'auto'))"/>
    <param name="parts" value="$(arg parts)" unless="$(eval parts in ('', 'auto'))"/>
    <param name="report_json" value="$(arg report_json)" unless="$(eval report_json in ('', 'none'))"/>
    <param name="confusion_png" value="$(arg confusion_png)" unless="$(eval confusion_png in ('', 'auto'))"/>
    <param name="allow_outside_data_dir" value="$(arg allow_outside_data_dir)"/>
    <param name="replace" value="$(arg replace)"/>
    <param name="algorithms" value="$(arg algorithms)"/>
    <param name="features" value="$(arg features)"/>
    <param name="test_size" value="$(arg test_size)"/>
    <param name="random_state" value="$(arg random_state)"/>
    <param name="split" value="$(arg split)"/>
    <param name="cv_folds" value="$(arg cv_folds)"/>
    <param name="selection" value="$(arg selection)"/>
    <param name="drop_empty" value="$(arg drop_empty)"/>
  </node>
</launch>
