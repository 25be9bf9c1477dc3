// --uav ros:driver: the common ROS drone-driver convention as a UAV link (docs/ros.md "driver").
//
// Out: `cmd_vel` geometry_msgs/Twist (body FLU, m/s and rad/s) at 20 Hz while flying, `takeoff` and
// `land` std_msgs/Empty. In: `odom` nav_msgs/Odometry (pose in ENU, twist in the child frame, FLU).
// Names are relative to the node's namespace (--ros-ns) and can be remapped (--ros-remap).
// The convention has no arming and no acks: arming is the console's own (it then streams cmd_vel),
// takeoff and landing are followed on the odometry's height.
#pragma once

#include <memory>

#include <asio/io_context.hpp>

#include "uav/ros/ros_link.hpp"

namespace g2u::uav::roslink {

std::unique_ptr<UavLink> make_driver_link(asio::io_context& io, const RosOptions& options);

}  // namespace g2u::uav::roslink
