// --uav ros:mavros: MAVROS's interface as a UAV link (docs/ros.md "Profile mavros").
//
// Out: `mavros/setpoint_velocity/cmd_vel_unstamped` geometry_msgs/Twist at 20 Hz while armed (body
// FLU: MAVROS must run with setpoint_velocity/mav_frame BODY_NED). In: `mavros/state`,
// `mavros/extended_state`, `mavros/local_position/pose`, `mavros/local_position/velocity_local`,
// `mavros/battery`. Services: `mavros/cmd/arming`, `mavros/set_mode`, `mavros/cmd/takeoff`,
// `mavros/cmd/land`, `mavros/cmd/command` (the gripper), called on a thread of the link's own,
// never on the loop. The mavros_msgs types are generated at build time from
// server/uav/ros/mavros_msgs (gen_mavros_msgs.py) and carry MAVROS's MD5 sums.
#pragma once

#include <memory>

#include <asio/io_context.hpp>

#include "uav/ros/ros_link.hpp"

namespace g2u::uav::roslink {

std::unique_ptr<UavLink> make_mavros_link(asio::io_context& io, const RosOptions& options);

}  // namespace g2u::uav::roslink
