// --ros-publish when roscpp was not found at configure time: a clear start error.
#include <stdexcept>

#include "ros_publish/glove_publisher.hpp"

namespace g2u::rospub {

std::unique_ptr<GlovePublisher> make_glove_publisher(const uav::roslink::RosOptions&) {
  throw std::runtime_error(
      "--ros-publish: this g2u was built without ROS (install the ROS packages with scripts/setup and "
      "configure again: docs/ros.md)");
}

}  // namespace g2u::rospub
