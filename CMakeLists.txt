cmake_minimum_required(VERSION 3.0.2)
project(sk_tracking)

find_package(catkin REQUIRED COMPONENTS
  message_generation
  std_msgs
  geometry_msgs
  sensor_msgs
)

catkin_python_setup()

# Every .msg in msg/ (Holistic, Gesture, ...).
add_message_files(DIRECTORY msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs sensor_msgs)

# Nodes: every executable file in scripts/.
file(GLOB SK_NODE_SCRIPTS ${PROJECT_SOURCE_DIR}/scripts/*)
catkin_install_python(PROGRAMS ${SK_NODE_SCRIPTS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

install(DIRECTORY launch config urdf rviz
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  # Every rostest launch file in test/.
  file(GLOB SK_ROSTESTS RELATIVE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test/*.test)
  foreach(sk_test ${SK_ROSTESTS})
    add_rostest(${sk_test})
  endforeach()
endif()
