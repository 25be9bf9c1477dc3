// ROS 1 as a UAV link (--uav ros:PROFILE): the console as a ROS node, no ROS header in this file.
//
// The profile `driver` speaks the common drone-driver convention (tello_driver, bebop_autonomy,
// hector_quadrotor): velocity on `cmd_vel` (geometry_msgs/Twist, body FLU), `takeoff` and `land`
// (std_msgs/Empty), telemetry from `odom` (nav_msgs/Odometry, REP 103 ENU / FLU). docs/ros.md.
// roscpp runs on its own threads (ros/ros_node.hpp); every callback is posted onto the console's
// loop, so the link, like every UavLink, is used from the loop thread only.
#pragma once

#include <map>
#include <memory>
#include <string>

#include <asio/io_context.hpp>

#include "uav/uav_link.hpp"

namespace g2u::uav::roslink {

/// How the console joins the ROS graph (g2u serve --ros-*).
struct RosOptions {
  std::string master_uri;  ///< --ros-master; empty: $ROS_MASTER_URI, else http://localhost:11311
  std::string ns;          ///< --ros-ns: the node's namespace (relative topics resolve in it); empty: "/"
  std::string node_name = "g2u";  ///< the node's name (anonymous suffix: no)
  /// --ros-remap FROM:=TO,...: ROS name remappings, e.g. cmd_vel:=/tello/cmd_vel (topic names).
  std::map<std::string, std::string> remap;
  double link_timeout_s = 1.0;  ///< no odometry for this long: the link is lost (default 1 s)
  /// --ros-mavros-mode: ros:mavros's control mode, set before arming (OFFBOARD for PX4, GUIDED for
  /// ArduPilot; default OFFBOARD).
  std::string mavros_mode = "OFFBOARD";
};

/// True when this g2u was built with roscpp (the ROS packages were installed at configure time).
bool built_with_ros();

/// Parses "a:=b,c:=d" (--ros-remap). Throws std::invalid_argument naming the bad item.
std::map<std::string, std::string> parse_remap(const std::string& text);

/// A UAV link for `profile` ("driver" or "mavros"). Throws std::runtime_error with a clear message for an
/// unknown profile, or when built without ROS. Joining the master happens in the background: a
/// missing master is a lost link (retried every 0.5 s), not a start error.
std::unique_ptr<UavLink> make_ros_link(asio::io_context& io, const std::string& profile,
                                       const RosOptions& options);

}  // namespace g2u::uav::roslink
