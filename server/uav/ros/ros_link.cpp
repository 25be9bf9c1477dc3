// The ROS link's factory (built with roscpp).
#include "uav/ros/ros_link.hpp"

#include <stdexcept>

#include "uav/ros/driver_link.hpp"
#include "uav/ros/mavros_link.hpp"

namespace g2u::uav::roslink {

bool built_with_ros() { return true; }

std::unique_ptr<UavLink> make_ros_link(asio::io_context& io, const std::string& profile,
                                       const RosOptions& options) {
  if (profile == "driver") return make_driver_link(io, options);
  if (profile == "mavros") return make_mavros_link(io, options);
  throw std::runtime_error("ros: unknown profile '" + profile + "' (expected ros:driver or ros:mavros)");
}

}  // namespace g2u::uav::roslink
