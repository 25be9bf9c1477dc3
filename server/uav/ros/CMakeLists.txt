# The ROS 1 link (--uav ros:PROFILE, docs/ros.md): roscpp and the standard messages through
# pkg-config. Without them the library still builds and make_ros_link says so at start.
find_package(PkgConfig REQUIRED)
# A local decision: pkg-config's G2U_ROS_FOUND is cached and would outlive G2U_WITH_ROS=OFF.
set(g2u_ros_found FALSE)
if(G2U_WITH_ROS)
  pkg_check_modules(G2U_ROS QUIET IMPORTED_TARGET roscpp geometry_msgs nav_msgs sensor_msgs std_msgs)
  set(g2u_ros_found ${G2U_ROS_FOUND})
endif()
# ros:mavros generates mavros_msgs with Debian's gencpp (python3-gencpp) at build time.
if(g2u_ros_found AND NOT EXISTS /usr/lib/gencpp/gen_cpp.py)
  message(STATUS "ROS: gencpp not found (python3-gencpp): g2u is built without the ROS link")
  set(g2u_ros_found FALSE)
endif()
if(g2u_ros_found)
  message(STATUS "ROS: roscpp ${G2U_ROS_roscpp_VERSION}: --uav ros:... enabled")
  add_library(g2u_ros STATIC ros_options.cpp ros_link.cpp ros_node.cpp link_base.cpp driver_link.cpp mavros_link.cpp)
  # mavros_msgs (not in Debian): C++ from server/uav/ros/mavros_msgs with Debian's gencpp.
  set(G2U_MAVROS_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
  file(GLOB G2U_MAVROS_DEFS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mavros_msgs/*/*)
  set(G2U_MAVROS_HEADERS)
  foreach(def ${G2U_MAVROS_DEFS})
    get_filename_component(name ${def} NAME_WE)
    list(APPEND G2U_MAVROS_HEADERS ${G2U_MAVROS_GEN}/mavros_msgs/${name}.h)
  endforeach()
  add_custom_command(OUTPUT ${G2U_MAVROS_HEADERS}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/gen_mavros_msgs.py --cpp ${G2U_MAVROS_GEN}
    DEPENDS ${G2U_MAVROS_DEFS} ${CMAKE_CURRENT_SOURCE_DIR}/gen_mavros_msgs.py
    COMMENT "mavros_msgs: generating C++ with gencpp")
  add_custom_target(g2u_mavros_msgs DEPENDS ${G2U_MAVROS_HEADERS})
  add_dependencies(g2u_ros g2u_mavros_msgs)
  target_include_directories(g2u_ros SYSTEM PRIVATE ${G2U_MAVROS_GEN})
  # ROS 1's generated message headers use std::allocator<void>::rebind, removed in C++20: these
  # translation units are C++17 (as websocketpp's, server/api); the headers they share with the
  # console are C++17-clean. roscpp's headers are not -Wshadow/-Wconversion clean: system headers.
  target_include_directories(g2u_ros SYSTEM PRIVATE ${G2U_ROS_INCLUDE_DIRS})
  target_link_libraries(g2u_ros PRIVATE PkgConfig::G2U_ROS)
  set_target_properties(g2u_ros PROPERTIES CXX_STANDARD 17)
else()
  message(STATUS "ROS: roscpp not found or G2U_WITH_ROS=OFF: g2u is built without the ROS link")
  add_library(g2u_ros STATIC ros_options.cpp without_ros.cpp)
endif()
target_include_directories(g2u_ros PUBLIC ${CMAKE_SOURCE_DIR}/server)
target_link_libraries(g2u_ros PUBLIC g2u_pipeline g2u_asio PRIVATE g2u_warnings)
# server/ros_publish follows the same decision.
set(G2U_ROS_ENABLED ${g2u_ros_found} CACHE INTERNAL "the ROS link is built")
