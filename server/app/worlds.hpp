// Simulator worlds by name: data/worlds/NAME.json, or a path to a world file.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "uav/sim/world.hpp"

namespace g2u::app {

/// The file a --world value names: a bare name is data/worlds/NAME.json of the source tree, a
/// value with a '/' or ending in .json is a path.
std::string world_path(const std::string& name_or_path);
/// Loads it; throws std::runtime_error with the loader's field-level message.
sim::World load_world(const std::string& name_or_path);
/// A world as the dashboard draws it (docs/api.md "World"): obstacles as centre + extents, gates,
/// graspable objects, the bounds and the start. An unreadable file gives {name, error, obstacles: []}.
nlohmann::json world_json(const std::string& name_or_path);

}  // namespace g2u::app
