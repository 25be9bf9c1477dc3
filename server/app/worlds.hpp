// Simulator worlds by name: data/worlds/NAME.json, or a path to a world file.
#pragma once

#include <string>

#include "uav/sim/world.hpp"

namespace g2u::app {

/// The file a --world value names: a bare name is data/worlds/NAME.json of the source tree, a
/// value with a '/' or ending in .json is a path.
std::string world_path(const std::string& name_or_path);
/// Loads it; throws std::runtime_error with the loader's field-level message.
sim::World load_world(const std::string& name_or_path);

}  // namespace g2u::app
