# --ros-publish (docs/ros.md): the glove as ROS topics, on the ROS link's node (server/uav/ros).
find_package(PkgConfig REQUIRED)
if(G2U_ROS_ENABLED)  # as the ROS link decided (server/uav/ros/CMakeLists.txt)
  pkg_check_modules(G2U_ROSPUB REQUIRED IMPORTED_TARGET roscpp geometry_msgs sensor_msgs std_msgs)
  add_library(g2u_ros_publish STATIC glove_publisher.cpp)
  # ROS 1 message headers are C++17 only (see server/uav/ros/CMakeLists.txt).
  target_include_directories(g2u_ros_publish SYSTEM PRIVATE ${G2U_ROSPUB_INCLUDE_DIRS})
  target_link_libraries(g2u_ros_publish PRIVATE PkgConfig::G2U_ROSPUB g2u_ros)
  set_target_properties(g2u_ros_publish PROPERTIES CXX_STANDARD 17)
else()
  add_library(g2u_ros_publish STATIC without_ros.cpp)
endif()
target_include_directories(g2u_ros_publish PUBLIC ${CMAKE_SOURCE_DIR}/server)
target_link_libraries(g2u_ros_publish PUBLIC g2u_pipeline PRIVATE g2u_ros g2u_warnings)
