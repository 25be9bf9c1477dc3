// Tests of calibration application: operation order, a known mounting rotation, magnetometer, validation.
#include "g2u/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using g2u::ImuCalibration;
using g2u::ImuSample;
using g2u::Vec3;

void expect_vec_near(Vec3 a, Vec3 b, double tol, const char* what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

TEST(Calibration, IdentityLeavesTheSampleUnchanged) {
  const ImuSample raw{{0.1, -0.2, 0.98}, {1.5, -2.5, 3.5}, {20, -5, -40}, true};
  const ImuSample out = g2u::apply(ImuCalibration{}, raw);
  EXPECT_EQ(out.acc_g, raw.acc_g);
  EXPECT_EQ(out.gyr_deg_s, raw.gyr_deg_s);
  EXPECT_EQ(out.mag_uT, raw.mag_uT);
  EXPECT_TRUE(out.has_mag);
}

TEST(Calibration, OffsetsScaleAndSoftIronInOrderWithoutMounting) {
  ImuCalibration cal;
  cal.acc_offset_g = {0.1, 0.0, -0.05};
  cal.acc_scale = {2.0, 1.0, 0.5};
  cal.gyro_bias_deg_s = {1.0, -1.0, 0.5};
  cal.mag_hard_iron_uT = {10, 20, 30};
  cal.mag_soft_iron = {2, 0, 0, 0, 1, 1, 0, 0, 1};
  const ImuSample raw{{0.6, 0.2, 1.05}, {2.0, 0.0, 0.5}, {11, 22, 33}, true};
  const ImuSample out = g2u::apply(cal, raw);
  expect_vec_near(out.acc_g, {1.0, 0.2, 0.55}, 1e-12, "acc = (raw - offset) * scale");
  expect_vec_near(out.gyr_deg_s, {1.0, 1.0, 0.0}, 1e-12, "gyr = raw - bias");
  expect_vec_near(out.mag_uT, {2.0, 5.0, 3.0}, 1e-12, "mag = soft * (raw - hard)");
}

// A sensor mounted rotated +90 deg about the hand's z axis: its x axis points along the hand's y.
// Flat and palm down, fingertips forward: the hand's (0,0,1) gravity and a yaw rate must come out
// in the hand frame, whatever the sensor reads.
TEST(Calibration, KnownMountingRotationMapsSensorAxesToHandAxes) {
  ImuCalibration cal;
  cal.mounting = g2u::from_axis_angle({0, 0, 1}, 90.0 * g2u::kDegToRad);  // sensor -> hand
  cal.gyro_bias_deg_s = {0.5, 0.0, 0.0};
  // Sensor x = hand y. A roll rate about the hand's y axis of 10 deg/s reads on sensor x (+bias).
  // Sensor y = hand -x. Fingertip-ward acceleration (hand +x) of 0.3 g reads on sensor -y.
  // Sensor z = hand z.
  const ImuSample raw{{0.0, -0.3, 1.0}, {10.5, 0.0, 0.0}, {30.0, 0.0, -40.0}, true};
  const ImuSample out = g2u::apply(cal, raw);
  expect_vec_near(out.acc_g, {0.3, 0.0, 1.0}, 1e-12, "acc in hand frame");
  expect_vec_near(out.gyr_deg_s, {0.0, 10.0, 0.0}, 1e-12,
                  "gyr: bias removed in the sensor frame, then rotated");
  expect_vec_near(out.mag_uT, {0.0, 30.0, -40.0}, 1e-12, "mag in hand frame");
}

TEST(Calibration, MountingAboutTiltedAxisPreservesNorms) {
  ImuCalibration cal;
  cal.mounting = g2u::from_axis_angle(g2u::normalized(Vec3{1, -2, 0.5}), 2.1);
  const ImuSample raw{{0.3, -0.4, 0.85}, {12, -7, 3}, {}, false};
  const ImuSample out = g2u::apply(cal, raw);
  EXPECT_NEAR(g2u::norm(out.acc_g), g2u::norm(raw.acc_g), 1e-12);
  EXPECT_NEAR(g2u::norm(out.gyr_deg_s), g2u::norm(raw.gyr_deg_s), 1e-12);
  EXPECT_FALSE(out.has_mag);
  EXPECT_EQ(out.mag_uT, (Vec3{}));  // without a magnetometer mag is left alone
  // Applying the inverse mounting to the output restores the raw sample.
  ImuCalibration inv;
  inv.mounting = g2u::conj(cal.mounting);
  const ImuSample back = g2u::apply(inv, out);
  expect_vec_near(back.acc_g, raw.acc_g, 1e-12, "round trip acc");
  expect_vec_near(back.gyr_deg_s, raw.gyr_deg_s, 1e-12, "round trip gyr");
}

TEST(Calibration, GloveFrameAppliesPerImuAndSkipsAbsent) {
  g2u::GloveCalibration cal;
  cal.imu[g2u::index_of(g2u::ImuId::wrist)].gyro_bias_deg_s = {1, 1, 1};
  cal.imu[g2u::index_of(g2u::ImuId::index)].gyro_bias_deg_s = {2, 2, 2};
  cal.imu[g2u::index_of(g2u::ImuId::ring)].gyro_bias_deg_s = {5, 5, 5};
  g2u::GloveFrame f;
  f.seq = 42;
  f.present_mask = 0b101;  // wrist, index
  f.imu[0].gyr_deg_s = {1, 1, 1};
  f.imu[2].gyr_deg_s = {3, 3, 3};
  f.imu[4].gyr_deg_s = {9, 9, 9};  // ring absent: untouched
  const g2u::GloveFrame out = g2u::apply(cal, f);
  EXPECT_EQ(out.seq, 42u);
  EXPECT_EQ(out.imu[0].gyr_deg_s, (Vec3{0, 0, 0}));
  EXPECT_EQ(out.imu[2].gyr_deg_s, (Vec3{1, 1, 1}));
  EXPECT_EQ(out.imu[4].gyr_deg_s, (Vec3{9, 9, 9}));
}

TEST(Calibration, ValidateRejectsBadCalibrations) {
  struct Case {
    const char* name;
    void (*mutate)(ImuCalibration&);
    const char* why;
  };
  const Case cases[] = {
      {"nan bias", [](ImuCalibration& c) { c.gyro_bias_deg_s.x = std::nan(""); }, "non-finite"},
      {"inf soft", [](ImuCalibration& c) { c.mag_soft_iron[4] = INFINITY; }, "non-finite"},
      {"non-unit mounting",
       [](ImuCalibration& c) {
         c.mounting = {1, 1, 0, 0};
       },
       "unit"},
      {"zero scale", [](ImuCalibration& c) { c.acc_scale.y = 0.0; }, "acc_scale"},
      {"singular soft", [](ImuCalibration& c) { c.mag_soft_iron = {1, 2, 3, 2, 4, 6, 0, 0, 1}; }, "singular"},
  };
  EXPECT_TRUE(g2u::validate(ImuCalibration{}));
  for (const Case& c : cases) {
    ImuCalibration cal;
    c.mutate(cal);
    std::string why;
    EXPECT_FALSE(g2u::validate(cal, &why)) << c.name;
    EXPECT_NE(why.find(c.why), std::string::npos) << c.name << ": " << why;
  }
  g2u::GloveCalibration glove;
  EXPECT_TRUE(g2u::validate(glove));
  glove.fingers[2].flex_closed_deg = std::nan("");
  EXPECT_FALSE(g2u::validate(glove));
  glove.fingers[2].flex_closed_deg = 80;
  glove.imu[5].acc_scale.z = 3.0;
  EXPECT_FALSE(g2u::validate(glove));
}

}  // namespace
