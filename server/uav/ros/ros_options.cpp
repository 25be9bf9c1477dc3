// --ros-remap parsing (built with or without ROS).
#include <stdexcept>

#include "uav/ros/ros_link.hpp"

namespace g2u::uav::roslink {

std::map<std::string, std::string> parse_remap(const std::string& text) {
  std::map<std::string, std::string> out;
  std::size_t at = 0;
  while (at <= text.size() && !text.empty()) {
    const std::size_t comma = text.find(',', at);
    const std::string item = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    const std::size_t sep = item.find(":=");
    if (sep == std::string::npos || sep == 0 || sep + 2 == item.size())
      throw std::invalid_argument("--ros-remap: expected FROM:=TO[,FROM:=TO...], got '" + item + "'");
    out[item.substr(0, sep)] = item.substr(sep + 2);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return out;
}

}  // namespace g2u::uav::roslink
