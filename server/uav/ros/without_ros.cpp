// The ROS link's factory when roscpp was not found at configure time: a clear start error.
#include <stdexcept>

#include "uav/ros/ros_link.hpp"

namespace g2u::uav::roslink {

bool built_with_ros() { return false; }

std::unique_ptr<UavLink> make_ros_link(asio::io_context&, const std::string& profile, const RosOptions&) {
  throw std::runtime_error(
      "ros:" + profile +
      ": this g2u was built without ROS (install the ROS packages with scripts/setup and "
      "configure again: docs/ros.md)");
}

}  // namespace g2u::uav::roslink
