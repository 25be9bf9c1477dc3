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

namespace {

nlohmann::json ned(Vec3 v) { return nlohmann::json::array({v.x, v.y, v.z}); }

}  // namespace

// The world a session flew in, in the shape the review page draws (docs/api.md "Sessions"):
// obstacles as centre + extents (box: north, east, down sizes; cylinder: radius, height), gates,
// graspable objects and the geofence. `name_or_path` is what --world was given (the session's
// config snapshot), resolved as the engine does. An unreadable file gives {"name", "error"}.
nlohmann::json world_json(const std::string& name_or_path) {
  using nlohmann::json;
  const sim::WorldLoad load = sim::load_world_file(world_path(name_or_path));
  if (!load.world) return {{"name", name_or_path}, {"error", load.error}, {"obstacles", json::array()}};
  const sim::World& w = *load.world;
  json obstacles = json::array();
  for (const sim::BoxObstacle& b : w.boxes) {
    obstacles.push_back({{"kind", "box"},
                         {"name", b.name},
                         {"center_ned_m", ned((b.min_ned_m + b.max_ned_m) * 0.5)},
                         {"size_m", ned(b.max_ned_m - b.min_ned_m)}});
  }
  for (const sim::CylinderObstacle& c : w.cylinders) {
    obstacles.push_back({{"kind", "cylinder"},
                         {"name", c.name},
                         {"center_ned_m", {c.north_m, c.east_m, -0.5 * (c.bottom_alt_m + c.top_alt_m)}},
                         {"radius_m", c.radius_m},
                         {"height_m", c.top_alt_m - c.bottom_alt_m}});
  }
  json gates = json::array();
  for (const sim::Gate& g : w.gates) {
    gates.push_back({{"name", g.name},
                     {"center_ned_m", ned(g.center_ned_m)},
                     {"heading_deg", g.heading_deg},
                     {"width_m", g.width_m},
                     {"height_m", g.height_m}});
  }
  json objects = json::array();
  for (const sim::GraspableObject& o : w.objects) {
    objects.push_back({{"name", o.name},
                       {"pos_ned_m", ned(o.pos_ned_m)},
                       {"grasp_radius_m", o.grasp_radius_m},
                       {"height_m", o.height_m}});
  }
  return {{"name", w.name},
          {"bounds_ned_m", {{"min", ned(w.bounds_min_ned_m)}, {"max", ned(w.bounds_max_ned_m)}}},
          {"obstacles", std::move(obstacles)},
          {"gates", std::move(gates)},
          {"objects", std::move(objects)},
          {"start", {{"pos_ned_m", ned(w.start.pos_ned_m)}, {"heading_deg", w.start.heading_deg}}}};
}

}  // namespace g2u::app
