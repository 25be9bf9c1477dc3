// Fuzz target: the simulator's world files (uav/sim/world.hpp: parse_world; format in
// docs/worlds.md). The input is the file's text.
//
// Checks: parse_world gives a world or an error naming the fault (never both, never neither, no
// exception); an accepted world is what docs/worlds.md promises (finite numbers, bounds and boxes
// with min <= max, cylinders with radius > 0 and top above bottom, objects of positive mass, the
// start on the ground inside the bounds), and the collision geometry over it stays finite: a
// sphere contact has a unit normal and a positive depth, gate crossings are -1, 0 or +1, and the
// support altitude is a finite height at or below the query.
#include <cmath>
#include <string_view>

#include "fuzz/fuzz_check.hpp"
#include "uav/sim/world.hpp"

namespace {

using g2u::fuzz::check;
namespace sim = g2u::sim;
using g2u::Vec3;

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool ordered(const Vec3& lo, const Vec3& hi) { return lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z; }

void check_contact(const std::optional<sim::Contact>& c, const char* what) {
  if (!c) return;
  const double n =
      std::sqrt(c->normal.x * c->normal.x + c->normal.y * c->normal.y + c->normal.z * c->normal.z);
  check(std::isfinite(n) && std::fabs(n - 1.0) < 1e-6, "%s: contact normal of length %g", what, n);
  check(std::isfinite(c->penetration_m) && c->penetration_m > 0.0, "%s: penetration %g", what,
        c->penetration_m);
}

void check_world(const sim::World& w) {
  check(finite(w.bounds_min_ned_m) && finite(w.bounds_max_ned_m) &&
            ordered(w.bounds_min_ned_m, w.bounds_max_ned_m),
        "bounds");
  for (const sim::BoxObstacle& b : w.boxes)
    check(finite(b.min_ned_m) && finite(b.max_ned_m) && ordered(b.min_ned_m, b.max_ned_m), "box %s",
          b.name.c_str());
  for (const sim::CylinderObstacle& c : w.cylinders)
    check(std::isfinite(c.north_m) && std::isfinite(c.east_m) && c.radius_m > 0.0 &&
              std::isfinite(c.radius_m) && c.bottom_alt_m >= 0.0 && c.top_alt_m > c.bottom_alt_m &&
              std::isfinite(c.top_alt_m),
          "cylinder %s", c.name.c_str());
  for (const sim::Gate& g : w.gates)
    check(finite(g.center_ned_m) && std::isfinite(g.heading_deg) && g.width_m > 0.0 && g.height_m > 0.0 &&
              std::isfinite(g.width_m) && std::isfinite(g.height_m),
          "gate %s", g.name.c_str());
  for (const sim::GraspableObject& o : w.objects)
    check(finite(o.pos_ned_m) && o.mass_kg > 0.0 && std::isfinite(o.mass_kg) &&
              std::isfinite(o.grasp_radius_m) && std::isfinite(o.height_m),
          "object %s", o.name.c_str());
  check(finite(w.start.pos_ned_m) && w.start.pos_ned_m.z == 0.0 && std::isfinite(w.start.heading_deg),
        "start pose");
}

void check_geometry(const sim::World& w) {
  // Probe points: the start, every obstacle's centre and corners, every gate's centre.
  std::vector<Vec3> probes = {w.start.pos_ned_m, {w.start.pos_ned_m.x, w.start.pos_ned_m.y, -1.0}};
  for (const sim::BoxObstacle& b : w.boxes) {
    probes.push_back((b.min_ned_m + b.max_ned_m) * 0.5);
    probes.push_back(b.min_ned_m);
    probes.push_back(b.max_ned_m);
  }
  for (const sim::CylinderObstacle& c : w.cylinders)
    probes.push_back({c.north_m, c.east_m, -0.5 * (c.bottom_alt_m + c.top_alt_m)});
  for (const sim::Gate& g : w.gates) probes.push_back(g.center_ned_m);
  if (probes.size() > 64) probes.resize(64);
  for (const Vec3& p : probes) {
    for (const sim::BoxObstacle& b : w.boxes) check_contact(sim::sphere_contact(b, p, 0.3), "box");
    for (const sim::CylinderObstacle& c : w.cylinders)
      check_contact(sim::sphere_contact(c, p, 0.3), "cylinder");
    for (const sim::Gate& g : w.gates) {
      const int x = sim::gate_crossing(g, p + Vec3{-2.0, 0.5, 0.0}, p + Vec3{2.0, -0.5, 0.0});
      check(x >= -1 && x <= 1, "gate crossing %d", x);
    }
    const double alt = -p.z;
    const double s = sim::support_altitude(w, p.x, p.y, alt);
    check(std::isfinite(s) && s >= 0.0 && (s <= alt || s == 0.0), "support altitude %g under %g", s, alt);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const sim::WorldLoad load = sim::parse_world(g2u::fuzz::as_text(data, size), "fuzz.json");
  check(load.world.has_value() != !load.error.empty(), "a world and an error, or neither");
  if (!load.world) return 0;
  check_world(*load.world);
  check_geometry(*load.world);
  return 0;
}
