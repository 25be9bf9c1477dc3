// Tests of g2u/math.hpp: quaternion rotation, Euler round trips.
#include "g2u/math.hpp"

#include <gtest/gtest.h>

namespace g2u {
namespace {

TEST(Math, RotationAboutZTakesXToY) {
  const Quat q = from_axis_angle({0, 0, 1}, kPi / 2);
  const Vec3 v = rotate(q, {1, 0, 0});
  EXPECT_NEAR(v.x, 0.0, 1e-12);
  EXPECT_NEAR(v.y, 1.0, 1e-12);
  EXPECT_NEAR(v.z, 0.0, 1e-12);
}

TEST(Math, EulerRoundTrip) {
  const Euler cases[] = {{0.1, -0.2, 0.3}, {-1.0, 0.5, -2.5}, {0.0, 1.2, 0.0}};
  for (const Euler& e : cases) {
    const Euler back = to_euler(from_euler(e));
    EXPECT_NEAR(back.roll_rad, e.roll_rad, 1e-12);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, 1e-12);
    EXPECT_NEAR(back.yaw_rad, e.yaw_rad, 1e-12);
  }
}

TEST(Math, ComposeMatchesSequentialRotation) {
  const Quat a = from_axis_angle({1, 0, 0}, 0.7);
  const Quat b = from_axis_angle({0, 1, 0}, -0.4);
  const Vec3 v{0.3, -1.2, 2.0};
  const Vec3 r1 = rotate(a * b, v);
  const Vec3 r2 = rotate(a, rotate(b, v));
  EXPECT_NEAR(r1.x, r2.x, 1e-12);
  EXPECT_NEAR(r1.y, r2.y, 1e-12);
  EXPECT_NEAR(r1.z, r2.z, 1e-12);
  EXPECT_NEAR(angle_of(from_rotation_vector({0, 0, 0.5})), 0.5, 1e-12);
}

}  // namespace
}  // namespace g2u
