<?xml version="1.0"?>
<package format="3">
  <name>sk_tracking</name>
  <version>0.1.0</version>
  <description>
    Gesture and body-pose control of ROS robots from a camera: MediaPipe landmarks
    published as Holistic messages, a CSV recorder, scikit-learn training and live
    detection, and gesture-driven robot control with safety stops.
  </description>
  <maintainer email="sk_tracking@example.org">sk_tracking developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend condition="$ROS_PYTHON_VERSION == 3">python3-setuptools</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>trajectory_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>diagnostic_updater</exec_depend>
  <exec_depend>dynamic_reconfigure</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>cv_bridge</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <!-- TF and robot models: the simulator broadcasts odom -> base_link, the launch files
       start robot_state_publisher and make robot_description with rosrun. -->
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rosbash</exec_depend>
  <!-- People in RViz: the perception nodes broadcast camera -> body_<id> (tf2_ros, above) and
       publish the skeletons as visualization_msgs/MarkerArray. -->
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <!-- rviz:=true (launch/rviz.launch): RViz itself (tf2_ros above also serves the camera
       frame's static transform, scripts/static_frame.py) -->
  <exec_depend>rviz</exec_depend>

  <!-- Python libraries with a rosdep key (ros/rosdistro rosdep/python.yaml; Debian packages).
       In the project's own set-up the venv's pinned versions (requirements.txt) shadow them.
       mediapipe, pybullet, skops, simple-pid and bezier have no rosdep key: pip only,
       listed in requirements.txt and the README. -->
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-opencv</exec_depend>
  <exec_depend>python3-sklearn</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-pandas</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <!-- cmd_vel_mux finds its default config with it -->
  <exec_depend>python3-rospkg</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rostopic</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>rosnode</test_depend>
  <test_depend>rosparam</test_depend>
  <test_depend>python3-pytest</test_depend>
  <!-- the RViz screenshot tests: a virtual screen, and Pillow to grab and save it -->
  <test_depend>xvfb</test_depend>
  <test_depend>python3-pil</test_depend>
</package>
