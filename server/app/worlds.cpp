// Simulator worlds by name.
#include "app/worlds.hpp"

#include <stdexcept>

namespace g2u::app {

std::string world_path(const std::string& name_or_path) {
  if (name_or_path.find('/') != std::string::npos || name_or_path.find(".json") != std::string::npos) {
    return name_or_path;
  }
  return std::string(G2U_DATA_DIR) + "/worlds/" + name_or_path + ".json";
}

sim::World load_world(const std::string& name_or_path) {
  sim::WorldLoad w = sim::load_world_file(world_path(name_or_path));
  if (!w.world) throw std::runtime_error("world: " + w.error);
  return *w.world;
}

}  // namespace g2u::app
