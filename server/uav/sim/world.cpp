// World geometry: sphere-vs-box and sphere-vs-cylinder contact, gate passage, support surfaces.
#include "uav/sim/world.hpp"

#include <cmath>

namespace g2u::sim {

std::optional<Contact> sphere_contact(const BoxObstacle& b, Vec3 c, double r) {
  const Vec3 q{clamp(c.x, b.min_ned_m.x, b.max_ned_m.x), clamp(c.y, b.min_ned_m.y, b.max_ned_m.y),
               clamp(c.z, b.min_ned_m.z, b.max_ned_m.z)};
  const Vec3 d = c - q;
  const double dist = norm(d);
  if (dist > 0.0) {
    if (dist >= r) return std::nullopt;
    return Contact{d / dist, r - dist};
  }
  // Centre inside the box: push out through the nearest face.
  const double faces[6] = {c.x - b.min_ned_m.x, b.max_ned_m.x - c.x, c.y - b.min_ned_m.y,
                           b.max_ned_m.y - c.y, c.z - b.min_ned_m.z, b.max_ned_m.z - c.z};
  static constexpr Vec3 kNormals[6] = {{-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
  int best = 0;
  for (int i = 1; i < 6; ++i) {
    if (faces[i] < faces[best]) best = i;
  }
  return Contact{kNormals[best], faces[best] + r};
}

std::optional<Contact> sphere_contact(const CylinderObstacle& cyl, Vec3 c, double r) {
  // Closest point of the solid cylinder to c, in NED (top at z = -top_alt_m).
  const double top_z = -cyl.top_alt_m, bottom_z = -cyl.bottom_alt_m;
  const double dn = c.x - cyl.north_m, de = c.y - cyl.east_m;
  const double radial = std::sqrt(dn * dn + de * de);
  const double s = radial > cyl.radius_m ? cyl.radius_m / radial : 1.0;
  const Vec3 q{cyl.north_m + dn * s, cyl.east_m + de * s, clamp(c.z, top_z, bottom_z)};
  const Vec3 d = c - q;
  const double dist = norm(d);
  if (dist > 0.0) {
    if (dist >= r) return std::nullopt;
    return Contact{d / dist, r - dist};
  }
  // Inside: leave through the side, the top or the bottom, whichever is nearest.
  const double side = cyl.radius_m - radial, up = c.z - top_z, down = bottom_z - c.z;
  if (side <= up && side <= down) {
    const Vec3 n = radial > 0.0 ? Vec3{dn / radial, de / radial, 0.0} : Vec3{1.0, 0.0, 0.0};
    return Contact{n, side + r};
  }
  if (up <= down) return Contact{{0, 0, -1}, up + r};
  return Contact{{0, 0, 1}, down + r};
}

int gate_crossing(const Gate& g, Vec3 p0, Vec3 p1) {
  const double h = g.heading_deg * kDegToRad;
  const Vec3 n{std::cos(h), std::sin(h), 0.0};
  const Vec3 t{-std::sin(h), std::cos(h), 0.0};
  const double s0 = dot(p0 - g.center_ned_m, n), s1 = dot(p1 - g.center_ned_m, n);
  const bool forward = s0 < 0.0 && s1 >= 0.0;
  const bool backward = s0 > 0.0 && s1 <= 0.0;
  if (!forward && !backward) return 0;
  const double f = s0 / (s0 - s1);
  const Vec3 pi = p0 + (p1 - p0) * f;
  const Vec3 off = pi - g.center_ned_m;
  if (std::fabs(dot(off, t)) > 0.5 * g.width_m || std::fabs(off.z) > 0.5 * g.height_m) return 0;
  return forward ? 1 : -1;
}

double support_altitude(const World& w, double north_m, double east_m, double alt_m) {
  double best = 0.0;
  for (const BoxObstacle& b : w.boxes) {
    const double top = -b.min_ned_m.z;
    if (north_m >= b.min_ned_m.x && north_m <= b.max_ned_m.x && east_m >= b.min_ned_m.y &&
        east_m <= b.max_ned_m.y && top <= alt_m && top > best) {
      best = top;
    }
  }
  for (const CylinderObstacle& c : w.cylinders) {
    if (std::hypot(north_m - c.north_m, east_m - c.east_m) <= c.radius_m && c.top_alt_m <= alt_m &&
        c.top_alt_m > best) {
      best = c.top_alt_m;
    }
  }
  return best;
}

}  // namespace g2u::sim
