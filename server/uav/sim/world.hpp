// The simulator's world: bounds, obstacles (boxes, vertical cylinders), gates, graspable objects;
// sphere collision and gate-passage geometry; the JSON loader (format in docs/worlds.md).
//
// Frame: local NED metres (x north, y east, z down) with the ground plane at z = 0, the same frame
// as Telemetry::pos_ned_m. World files write heights as altitudes (alt_m, up) for readability;
// the loader converts them.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "g2u/math.hpp"
#include "uav/sim/wind.hpp"

namespace g2u::sim {

/// An axis-aligned box, solid. min/max corners in NED (min.z is the top: the most negative z).
struct BoxObstacle {
  std::string name;
  Vec3 min_ned_m;
  Vec3 max_ned_m;
};

/// A vertical cylinder, solid, between two altitudes.
struct CylinderObstacle {
  std::string name;
  double north_m = 0.0, east_m = 0.0;  ///< axis position, m
  double radius_m = 0.5;               ///< m, > 0
  double bottom_alt_m = 0.0;           ///< m, >= 0
  double top_alt_m = 2.0;              ///< m, > bottom
};

/// A rectangular frame to fly through (not solid: only passage is detected).
struct Gate {
  std::string name;
  Vec3 center_ned_m;         ///< centre of the opening, NED m
  double heading_deg = 0.0;  ///< direction of the passage normal, deg clockwise from north
  double width_m = 2.0;      ///< opening width, m
  double height_m = 2.0;     ///< opening height, m
};

/// An object the gripper can pick up. Its position is its grasp point (top centre).
struct GraspableObject {
  std::string name;
  Vec3 pos_ned_m;               ///< grasp point at load time, NED m
  double mass_kg = 0.3;         ///< kg, > 0
  double grasp_radius_m = 0.3;  ///< the gripper grasps it when closed within this distance, m
  double height_m = 0.2;        ///< grasp point above the surface it rests on, m
};

/// Where the drone starts.
struct StartPose {
  Vec3 pos_ned_m;            ///< z must be 0 (on the ground)
  double heading_deg = 0.0;  ///< deg clockwise from north
};

/// The static world description (what a world file holds).
struct World {
  std::string name = "empty";
  Vec3 bounds_min_ned_m{-100.0, -100.0, -50.0};  ///< geofence: min corner (z = -ceiling)
  Vec3 bounds_max_ned_m{100.0, 100.0, 0.0};      ///< max corner (z = 0: the ground)
  std::vector<BoxObstacle> boxes;
  std::vector<CylinderObstacle> cylinders;
  std::vector<Gate> gates;
  std::vector<GraspableObject> objects;
  StartPose start;
  WindParams wind;
};

/// Contact of a sphere with a solid: the sphere overlaps it.
struct Contact {
  Vec3 normal;               ///< unit vector out of the solid, toward the sphere centre
  double penetration_m = 0;  ///< overlap depth, m, > 0
};

/// Contact of a sphere (centre c, radius r) with a box or a cylinder; nullopt when apart.
std::optional<Contact> sphere_contact(const BoxObstacle& b, Vec3 c, double r);
std::optional<Contact> sphere_contact(const CylinderObstacle& cyl, Vec3 c, double r);

/// Passage through a gate by the segment p0 -> p1: +1 along the gate heading, -1 against it,
/// 0 when the segment does not cross the gate plane inside the opening.
int gate_crossing(const Gate& g, Vec3 p0, Vec3 p1);

/// Altitude (m, up) of the highest solid top under (north, east) that lies at or below alt_m,
/// or 0 (the ground). Where a dropped object comes to rest.
double support_altitude(const World& w, double north_m, double east_m, double alt_m);

/// Result of loading a world: world is set on success, else error names the field and the fault,
/// e.g. "warehouse.json: obstacles[2].alt_m: expected [low, high] with low < high".
struct WorldLoad {
  std::optional<World> world;
  std::string error;
};

/// Parses a world from JSON text; source names the text in error messages (a file name).
WorldLoad parse_world(std::string_view json_text, std::string_view source = "world");
/// Reads and parses a world file. Start-up use only (file I/O).
WorldLoad load_world_file(const std::string& path);

}  // namespace g2u::sim
