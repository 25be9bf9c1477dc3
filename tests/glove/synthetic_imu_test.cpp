// Tests of the synthetic IMU model: rest readings, gyro integration recovers the orientation,
// finger flex is local to its finger, spikes are removed by the firmware's median filter,
// quantisation/saturation, magnetic field and disturbances, determinism.
#include "glove/synthetic_imu.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "g2u_fw/median_filter.hpp"
#include "glove/glove_model.hpp"

namespace g2u::glove {
namespace {

constexpr double kRate = 200.0;

HandState pose(double roll_deg, double pitch_deg, double yaw_deg) {
  HandState h;
  h.wrist_q = from_euler({roll_deg * kDegToRad, pitch_deg * kDegToRad, yaw_deg * kDegToRad});
  return h;
}

SyntheticImuParams all_imus(const ImuErrorParams& e) {
  SyntheticImuParams p;
  p.layout_mask = 0x3F;
  p.mag_mask = 0x3F;
  p.errors = e;
  return p;
}

double angle_between_deg(Quat a, Quat b) { return angle_of(conj(a) * b) * kRadToDeg; }

TEST(SyntheticImu, AtRestAccIsOneGAndGyroIsTheBias) {
  ImuErrorParams e;  // datasheet defaults: bias, walk, scale, quantisation on
  e.noise_scale = 0.0;
  e.acc_bias_sigma_g = 0.0;
  e.acc_bias_walk_g_rts = 0.0;
  e.acc_scale_sigma = 0.0;
  e.spike_rate_hz = 0.0;
  const struct {
    double roll, pitch, yaw;
  } poses[] = {{0, 0, 0}, {30, -20, 100}, {-170, 60, -45}, {90, 0, 0}};
  for (const auto& ps : poses) {
    const FunctionMotion still([&](double) { return pose(ps.roll, ps.pitch, ps.yaw); });
    SyntheticImu imu(all_imus(e), 42);
    for (int k = 0; k < 400; ++k) {
      const ImuSet s = imu.sample(still, k / kRate);
      for (int i = 0; i < kImuCount; ++i) {
        const ImuSample& r = s[static_cast<std::size_t>(i)];
        const double lsb_acc = 8.0 / 32768.0, lsb_gyr = 1000.0 / 32768.0;
        EXPECT_NEAR(norm(r.acc_g), 1.0, 2 * lsb_acc) << i;
        const Vec3 bias = imu.state().imu[static_cast<std::size_t>(i)].gyr_bias_dps;
        EXPECT_NEAR(r.gyr_deg_s.x, bias.x, lsb_gyr) << i;
        EXPECT_NEAR(r.gyr_deg_s.y, bias.y, lsb_gyr) << i;
        EXPECT_NEAR(r.gyr_deg_s.z, bias.z, lsb_gyr) << i;
      }
    }
  }
  // Flat and palm down reads (0, 0, +1 g) (docs/gestures.md, "Frames and signs").
  const FunctionMotion flat([](double) { return HandState{}; });
  const ImuSample r = ideal_sample(flat, 0.0, ImuId::wrist, kDefaultEarthField_uT);
  EXPECT_NEAR(r.acc_g.z, 1.0, 1e-9);
  EXPECT_NEAR(r.acc_g.x, 0.0, 1e-9);
  EXPECT_NEAR(r.mag_uT.y, 19.0, 1e-9);
  EXPECT_NEAR(r.mag_uT.z, -45.0, 1e-9);
}

TEST(SyntheticImu, NoisyRestAveragesToTheBiasWithDatasheetSpread) {
  ImuErrorParams e;
  e.spike_rate_hz = 0.0;
  e.gyr_bias_walk_dps_rts = 0.0;
  const FunctionMotion flat([](double) { return HandState{}; });
  SyntheticImu imu(all_imus(e), 3);
  const int n = 2000;
  Vec3 sum, sq;
  for (int k = 0; k < n; ++k) {
    const Vec3 g = imu.sample(flat, k / kRate)[0].gyr_deg_s;
    sum = sum + g;
    sq = sq + Vec3{g.x * g.x, g.y * g.y, g.z * g.z};
  }
  const Vec3 mean = sum / n;
  const Vec3 bias = imu.state().imu[0].gyr_bias_dps;
  EXPECT_NEAR(mean.x, bias.x, 0.02);
  EXPECT_NEAR(mean.y, bias.y, 0.02);
  const double sd = std::sqrt(sq.x / n - mean.x * mean.x);
  const double want = 0.01 * std::sqrt(92.0);  // 0.096 dps rms
  EXPECT_NEAR(sd, want, 0.25 * want);
}

// A rotation about a wandering axis at up to ~200 deg/s; integrating the ideal gyro (body rates)
// at 200 Hz must land on the motion's own orientation.
TEST(SyntheticImu, IntegratingTheGyroRecoversTheOrientation) {
  const FunctionMotion spin([](double t) {
    HandState h;
    h.wrist_q = from_euler({0.8 * std::sin(1.3 * t), 0.6 * std::sin(0.7 * t + 0.4), 2.0 * std::sin(0.5 * t)});
    h.flex_deg[1] = 40.0 + 40.0 * std::sin(2.0 * t);  // index finger moving too
    return h;
  });
  SyntheticImu imu(all_imus(ImuErrorParams::ideal()), 1);
  Quat qw = spin.at(0).wrist_q;
  Quat qi = finger_orientation(spin.at(0), 1);
  ImuSet prev = imu.sample(spin, 0.0);
  const int n = static_cast<int>(10 * kRate);
  for (int k = 1; k <= n; ++k) {
    const ImuSet cur = imu.sample(spin, k / kRate);
    const Vec3 w_mid = (prev[0].gyr_deg_s + cur[0].gyr_deg_s) * (0.5 * kDegToRad / kRate);
    const Vec3 i_mid = (prev[2].gyr_deg_s + cur[2].gyr_deg_s) * (0.5 * kDegToRad / kRate);
    qw = normalized(qw * from_rotation_vector(w_mid));
    qi = normalized(qi * from_rotation_vector(i_mid));
    prev = cur;
  }
  const HandState end = spin.at(n / kRate);
  EXPECT_LT(angle_between_deg(qw, end.wrist_q), 0.5);
  EXPECT_LT(angle_between_deg(qi, finger_orientation(end, 1)), 0.5);
  // And it must be a real test: the total rotation is large.
  EXPECT_GT(angle_between_deg(spin.at(0).wrist_q, end.wrist_q), 20.0);
}

TEST(SyntheticImu, FingerFlexChangesOnlyThatFingersReadings) {
  auto make = [](bool flex_index) {
    return FunctionMotion([flex_index](double t) {
      HandState h = pose(10, 5, 30);
      h.flex_deg = {10, 10, 10, 10, 10};
      if (flex_index) h.flex_deg[1] = 10 + 70 * (1 - std::cos(3 * t)) / 2;
      return h;
    });
  };
  const FunctionMotion base = make(false), flexed = make(true);
  SyntheticImu a(all_imus(ImuErrorParams{}), 9), b(all_imus(ImuErrorParams{}), 9);
  bool index_differs = false;
  for (int k = 0; k < 400; ++k) {
    const ImuSet ra = a.sample(base, k / kRate), rb = b.sample(flexed, k / kRate);
    for (int i = 0; i < kImuCount; ++i) {
      const auto& x = ra[static_cast<std::size_t>(i)];
      const auto& y = rb[static_cast<std::size_t>(i)];
      const bool same = x.acc_g == y.acc_g && x.gyr_deg_s == y.gyr_deg_s && x.mag_uT == y.mag_uT;
      if (i == index_of(ImuId::index)) {
        index_differs = index_differs || !same;
      } else {
        EXPECT_TRUE(same) << "imu " << i << " at k " << k;
      }
    }
  }
  EXPECT_TRUE(index_differs);
}

TEST(SyntheticImu, ClosingIsPositiveFlexAboutTheHandYAxis) {
  // Index closing from 0 to 90 deg over 1 s with the hand flat.
  const FunctionMotion close([](double t) {
    HandState h;
    h.flex_deg[1] = 90.0 * clamp(t, 0.0, 1.0);
    return h;
  });
  const ImuSample mid = ideal_sample(close, 0.5, ImuId::index, kDefaultEarthField_uT);
  EXPECT_NEAR(mid.gyr_deg_s.y, 90.0, 0.01);  // + rate about y while closing
  EXPECT_NEAR(mid.gyr_deg_s.x, 0.0, 1e-6);
  const ImuSample closed = ideal_sample(close, 2.0, ImuId::index, kDefaultEarthField_uT);
  EXPECT_NEAR(closed.acc_g.x, -1.0, 1e-9);  // the fingertip axis points down
  EXPECT_NEAR(closed.acc_g.z, 0.0, 1e-9);
}

TEST(SyntheticImu, SpikesAreRemovedByTheFirmwareMedianFilter) {
  ImuErrorParams e = ImuErrorParams::ideal();
  // 1 spike per IMU per second (5x the default). Two spikes on the same channel within one window
  // of 3 would pass the filter (its documented limit); at this rate about 0.2 such pairs are
  // expected in the run, and the seed is fixed.
  e.spike_rate_hz = 1.0;
  e.quantise = true;
  const FunctionMotion still([](double) { return pose(0, 10, 0); });
  SyntheticImu imu(all_imus(e), 5);
  std::array<fw::ImuMedianFilter<7>, kImuCount> filters;
  for (auto& f : filters) f.set_half_width(1);
  const ImuSample truth = ideal_sample(still, 0, ImuId::wrist, kDefaultEarthField_uT);
  int raw_outliers = 0, filtered_outliers = 0;
  for (int k = 0; k < 6000; ++k) {
    const ImuSet s = imu.sample(still, k / kRate);
    for (std::size_t i = 0; i < s.size(); ++i) {
      double acc[3] = {s[i].acc_g.x, s[i].acc_g.y, s[i].acc_g.z};
      double gyr[3] = {s[i].gyr_deg_s.x, s[i].gyr_deg_s.y, s[i].gyr_deg_s.z};
      double mag[3] = {s[i].mag_uT.x, s[i].mag_uT.y, s[i].mag_uT.z};
      raw_outliers += std::fabs(acc[0] - truth.acc_g.x) > 0.1 || std::fabs(gyr[2]) > 5 ||
                      std::fabs(mag[1] - truth.mag_uT.y) > 5;
      filters[i].update(acc, gyr, mag);
      if (k < 2) continue;
      filtered_outliers += std::fabs(acc[0] - truth.acc_g.x) > 0.1 ||
                           std::fabs(acc[2] - truth.acc_g.z) > 0.1 || std::fabs(gyr[0]) > 5 ||
                           std::fabs(gyr[2]) > 5 || std::fabs(mag[1] - truth.mag_uT.y) > 5;
    }
  }
  EXPECT_GT(imu.state().spikes, 120u);
  EXPECT_GT(raw_outliers, 50);
  EXPECT_EQ(filtered_outliers, 0);
}

TEST(SyntheticImu, QuantisesAndSaturatesAtFullScale) {
  ImuErrorParams e = ImuErrorParams::ideal();
  e.quantise = true;
  const FunctionMotion fast([](double t) {  // 1500 deg/s about z
    HandState h;
    h.wrist_q = from_axis_angle({0, 0, 1}, 1500.0 * kDegToRad * t);
    return h;
  });
  SyntheticImu imu(all_imus(e), 1);
  const ImuSample s = imu.sample(fast, 0.1)[0];
  EXPECT_DOUBLE_EQ(s.gyr_deg_s.z, 32767.0 * 1000.0 / 32768.0);
  const double lsb = 8.0 / 32768.0;
  EXPECT_DOUBLE_EQ(std::round(s.acc_g.z / lsb) * lsb, s.acc_g.z);
  EXPECT_DOUBLE_EQ(std::round(s.mag_uT.y / 0.15) * 0.15, s.mag_uT.y);
}

TEST(SyntheticImu, ScriptedMagneticDisturbanceAddsItsField) {
  SyntheticImuParams p = all_imus(ImuErrorParams::ideal());
  p.disturbances.push_back({10.0, 5.0, {20.0, 0.0, 0.0}});
  const FunctionMotion flat([](double) { return HandState{}; });
  SyntheticImu imu(p, 1);
  EXPECT_NEAR(imu.sample(flat, 5.0)[0].mag_uT.x, 0.0, 1e-9);
  EXPECT_NEAR(imu.sample(flat, 12.5)[0].mag_uT.x, 20.0, 1e-9);  // plateau
  EXPECT_NEAR(imu.sample(flat, 16.0)[0].mag_uT.x, 0.0, 1e-9);

  ImuErrorParams random = ImuErrorParams::ideal();
  random.mag_disturbance_per_min = 6.0;
  SyntheticImu r(all_imus(random), 11);
  double max_dev = 0.0;
  for (int k = 0; k < 120 * 20; ++k) {
    const ImuSample s = r.sample(flat, k / 20.0)[0];
    max_dev = std::max(max_dev, norm(s.mag_uT - kDefaultEarthField_uT));
  }
  EXPECT_GT(r.state().random_episodes.size(), 3u);
  EXPECT_GT(max_dev, 5.0);
}

TEST(GloveModel, SameSeedSameBytesDifferentSeedDifferentBytes) {
  auto motion = std::make_shared<FunctionMotion>([](double t) {
    HandState h = pose(20 * std::sin(t), 10 * std::cos(0.5 * t), 5 * t);
    h.flex_deg = {20, 30 + 20 * std::sin(2 * t), 40, 0, 0};
    return h;
  });
  ScenarioSpec spec;
  GloveModelParams p;
  p.seed = 77;
  GloveModel a(p, imu_params_for(spec, 0x0F), motion), b(p, imu_params_for(spec, 0x0F), motion);
  p.seed = 78;
  GloveModel c(p, imu_params_for(spec, 0x0F), motion);
  int differing = 0;
  for (int k = 0; k < 1000; ++k) {
    const std::string fa(a.next().bytes), fb(b.next().bytes), fc(c.next().bytes);
    ASSERT_FALSE(fa.empty());
    ASSERT_EQ(fa, fb) << k;
    differing += fa != fc;
  }
  EXPECT_GT(differing, 990);
}

}  // namespace
}  // namespace g2u::glove
