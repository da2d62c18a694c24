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
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>cv_bridge</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>roslaunch</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rostopic</test_depend>
</package>
