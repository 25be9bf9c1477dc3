// Tests of the finger complementary filter against synthetic ground truth, and its edge cases.
#include "g2u/finger_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "pipeline/hand_synth.hpp"

namespace g2u {
namespace {

using test::GloveSynth;
using test::HandTruth;
using test::SynthNoise;

constexpr int kIndex = 1;  // finger slot of the index finger (ImuId::index - 1)

HandTruth pose(Quat wrist_q, double flex_deg) {
  HandTruth h;
  h.wrist_q = wrist_q;
  h.flex_deg.fill(flex_deg);
  return h;
}

Quat tilted(double pitch_deg, double roll_deg, double yaw_deg) {
  return from_euler({roll_deg * kDegToRad, pitch_deg * kDegToRad, yaw_deg * kDegToRad});
}

TEST(FingerFilter, AccFlexHasClosingPositiveForAnyHandTilt) {
  struct Case {
    double pitch, roll, yaw, flex;
  };
  const Case cases[] = {{0, 0, 0, 30},      {0, 0, 0, -10},  {25, 0, 40, 60}, {-30, 15, -90, 45},
                        {10, -40, 170, 90}, {60, 10, 0, 20}, {-70, 0, 0, 100}};
  GloveSynth synth(1, SynthNoise{0, 0, {}, 0.0});
  for (const Case& c : cases) {
    const GloveFrame f = synth.frame(0, pose(tilted(c.pitch, c.roll, c.yaw), c.flex), test::kIndexMiddle);
    EXPECT_NEAR(FingerFilter::acc_flex_deg(f.imu[0].acc_g, f.imu[2].acc_g), c.flex, 1e-9)
        << c.pitch << " " << c.roll << " " << c.flex;
  }
}

TEST(FingerFilter, TiltedHandWithStraightFingersReadsZero) {
  const Quat hands[] = {tilted(0, 0, 0), tilted(30, 0, 0), tilted(-35, 20, 90), tilted(10, -45, -120)};
  for (const Quat& q : hands) {
    FingerFilter ff;
    GloveSynth synth(2, SynthNoise{0.3, 0.01, {}, 0.03});
    std::array<FingerState, kFingerCount> out{};
    for (int k = 0; k <= 300; ++k)
      out = ff.update(synth.frame(10'000u * k, pose(q, 0.0), test::kIndexMiddle));
    EXPECT_TRUE(out[kIndex].present);
    EXPECT_FALSE(out[0].present);  // no thumb IMU
    EXPECT_NEAR(out[kIndex].flex_deg, 0.0, 0.5);
    EXPECT_NEAR(out[kIndex].closure, 0.0, 0.01);
  }
}

struct FlexionCase {
  double freq_hz;
  double rate_hz;
  double lever_m;
};

class FingerFilterFlexion : public ::testing::TestWithParam<FlexionCase> {};

// Flexion at 1-3 Hz, 30 deg amplitude around 35 deg, hand tilted, noisy sensors and the finger IMU's
// own tangential/centripetal acceleration (its lever 25 or 35 mm against the filter's 30 mm):
// RMSE must stay under 2 deg.
TEST_P(FingerFilterFlexion, RmseUnderTwoDegrees) {
  const FlexionCase c = GetParam();
  FingerFilter ff;
  GloveSynth synth(3, SynthNoise{0.5, 0.015, {}, c.lever_m});
  const double w = 2.0 * kPi * c.freq_hz;
  const double amp = 30.0;
  const auto dt_us = static_cast<std::uint64_t>(std::llround(1e6 / c.rate_hz));
  double sq = 0.0;
  int n = 0;
  for (std::uint64_t t = 0; t < 20'000'000u; t += dt_us) {
    const double ts = static_cast<double>(t) * 1e-6;
    HandTruth h = pose(tilted(20, -10, 30), 35.0 + amp * std::sin(w * ts));
    h.flex_rate_deg_s.fill(amp * w * std::cos(w * ts));
    h.flex_acc_deg_s2.fill(-amp * w * w * std::sin(w * ts));
    const auto out = ff.update(synth.frame(t, h, test::kIndexMiddle));
    if (ts < 2.0) continue;  // settle
    const double e = out[kIndex].flex_deg - h.flex_deg[kIndex];
    sq += e * e;
    ++n;
  }
  const double rmse = std::sqrt(sq / n);
  RecordProperty("rmse_deg", std::to_string(rmse));
  EXPECT_LT(rmse, 2.0) << "f=" << c.freq_hz << " Hz at " << c.rate_hz << " Hz, lever " << c.lever_m;
}

INSTANTIATE_TEST_SUITE_P(Table, FingerFilterFlexion,
                         ::testing::Values(FlexionCase{1, 100, 0.025}, FlexionCase{2, 100, 0.035},
                                           FlexionCase{3, 100, 0.025}, FlexionCase{3, 100, 0.035},
                                           FlexionCase{1, 200, 0.035}, FlexionCase{2, 200, 0.025},
                                           FlexionCase{3, 200, 0.025}, FlexionCase{3, 200, 0.035}));

// Biased gyros, bias removed by the mean of a 5 s still window (the calibration's job, simplified);
// then one minute at rest: the estimate must move less than 0.5 deg.
TEST(FingerFilter, DriftAtRestAfterStillWindowBiasRemoval) {
  SynthNoise noise{0.3, 0.01, {}, 0.03};
  noise.gyro_bias_deg_s[0] = {1.2, -0.8, 0.5};
  noise.gyro_bias_deg_s[2] = {-0.7, 2.5, 1.0};
  noise.gyro_bias_deg_s[3] = {0.4, -3.0, 0.2};
  GloveSynth synth(4, noise);
  const HandTruth h = pose(tilted(15, 5, 0), 25.0);
  constexpr std::uint64_t kDt = 10'000;
  std::uint64_t t = 0;
  std::array<Vec3, kImuCount> sum{};
  int n = 0;
  for (; t < 5'000'000u; t += kDt, ++n) {
    const GloveFrame f = synth.frame(t, h, test::kIndexMiddle);
    for (int i = 0; i < kImuCount; ++i) sum[i] = sum[i] + f.imu[i].gyr_deg_s;
  }
  FingerFilter ff;
  std::vector<double> flex;
  for (; t < 66'000'000u; t += kDt) {
    GloveFrame f = synth.frame(t, h, test::kIndexMiddle);
    for (int i = 0; i < kImuCount; ++i) f.imu[i].gyr_deg_s = f.imu[i].gyr_deg_s - sum[i] / n;
    flex.push_back(ff.update(f)[kIndex].flex_deg);
  }
  const auto mean = [&](std::size_t from, std::size_t count) {
    double s = 0;
    for (std::size_t k = from; k < from + count; ++k) s += flex[k];
    return s / static_cast<double>(count);
  };
  const double start = mean(100, 200);  // 1-3 s after start
  const double end = mean(flex.size() - 200, 200);
  EXPECT_LT(std::fabs(end - start), 0.5) << "drift over one minute";
  EXPECT_NEAR(end, 25.0, 0.5);
}

TEST(FingerFilter, MissingFingerTimesOutAndReinitialisesOnReturn) {
  FingerFilter ff;
  GloveSynth synth(5);
  for (std::uint64_t t = 0; t <= 1'000'000u; t += 10'000)
    ff.update(synth.frame(t, pose(Quat{}, 20.0), test::kIndexMiddle));
  struct Step {
    std::uint64_t t_us;
    unsigned mask;
    bool index_present;
  };
  // Index (last seen at 1.0 s) drops out while middle stays: present up to 200 ms, then not;
  // it comes back at 60 deg and is re-initialised there at once.
  const Step steps[] = {{1'100'000, 1u << 2, true},
                        {1'200'000, 1u << 2, true},
                        {1'210'000, 1u << 2, false},
                        {1'260'000, 1u << 2, false},
                        {1'270'000, test::kIndexMiddle, true}};
  for (const Step& s : steps) {
    const double flex = s.mask == test::kIndexMiddle ? 60.0 : 20.0;
    const auto out = ff.update(synth.frame(s.t_us, pose(Quat{}, flex), s.mask));
    EXPECT_EQ(out[kIndex].present, s.index_present) << s.t_us;
    EXPECT_TRUE(out[kIndex + 1].present);
    if (s.mask == test::kIndexMiddle) {
      EXPECT_NEAR(out[kIndex].flex_deg, 60.0, 1e-6);
    }
  }
  EXPECT_EQ(ff.state().counters.timeouts, 1u);
}

TEST(FingerFilter, NonPositiveDtAndClockJumpsDoNotIntegrate) {
  FingerFilter ff;
  GloveSynth synth(6, SynthNoise{0, 0, {}, 0.0});
  std::uint64_t t = 1'000'000;
  for (int k = 0; k < 100; ++k, t += 10'000)
    ff.update(synth.frame(t, pose(Quat{}, 10.0), test::kIndexMiddle));
  const double before = ff.state().fingers[kIndex].flex_deg;
  // Duplicate and reordered stamps carrying a huge rate: ignored.
  HandTruth spin = pose(Quat{}, 10.0);
  spin.flex_rate_deg_s.fill(1000.0);
  for (std::uint64_t bad : {t - 10'000, t - 50'000}) {
    const auto out = ff.update(synth.frame(bad, spin, test::kIndexMiddle));
    EXPECT_DOUBLE_EQ(out[kIndex].flex_deg, before);
  }
  EXPECT_EQ(ff.state().counters.non_positive_dt, 4u);  // index and middle, twice
  // A 2 s gap with a new pose and the huge rate: re-initialised from the accelerometer, not integrated.
  t += 2'000'000;
  HandTruth jumped = pose(Quat{}, 50.0);
  jumped.flex_rate_deg_s.fill(1000.0);
  auto out = ff.update(synth.frame(t, jumped, test::kIndexMiddle));
  EXPECT_NEAR(out[kIndex].flex_deg, 50.0, 1e-6);
  // The glove restarts its clock (t back to near 0): re-initialised too.
  out = ff.update(synth.frame(20'000, pose(Quat{}, 5.0), test::kIndexMiddle));
  EXPECT_NEAR(out[kIndex].flex_deg, 5.0, 1e-6);
  EXPECT_EQ(ff.state().counters.clock_jumps, 4u);
}

TEST(FingerFilter, NonFiniteSamplesAreIgnoredAndCounted) {
  FingerFilter ff;
  GloveSynth synth(7);
  std::uint64_t t = 0;
  for (; t < 500'000u; t += 10'000) ff.update(synth.frame(t, pose(Quat{}, 30.0), test::kIndexMiddle));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  GloveFrame f = synth.frame(t, pose(Quat{}, 30.0), test::kIndexMiddle);
  f.imu[2].gyr_deg_s.y = nan;
  auto out = ff.update(f);
  EXPECT_TRUE(std::isfinite(out[kIndex].flex_deg));
  EXPECT_NEAR(out[kIndex].flex_deg, 30.0, 0.5);
  f = synth.frame(t += 10'000, pose(Quat{}, 30.0), test::kIndexMiddle);
  f.imu[0].acc_g.x = std::numeric_limits<double>::infinity();
  out = ff.update(f);
  EXPECT_TRUE(std::isfinite(out[kIndex].flex_deg));
  EXPECT_TRUE(std::isfinite(out[kIndex + 1].closure));
  EXPECT_EQ(ff.state().counters.non_finite, 2u);
}

TEST(FingerFilter, SaturatedGyroFallsBackToAccelerometer) {
  FingerFilter ff;
  GloveSynth synth(8, SynthNoise{0, 0, {}, 0.0});
  std::uint64_t t = 0;
  for (; t < 500'000u; t += 10'000) ff.update(synth.frame(t, pose(Quat{}, 10.0), test::kIndexMiddle));
  HandTruth h = pose(Quat{}, 40.0);
  h.flex_rate_deg_s.fill(2000.0);  // clipped by the sensor
  const auto out = ff.update(synth.frame(t, h, test::kIndexMiddle));
  EXPECT_NEAR(out[kIndex].flex_deg, 40.0, 1e-6);
  EXPECT_EQ(ff.state().counters.gyro_saturated, 2u);
}

TEST(FingerFilter, ClosureMapsCalibratedRange) {
  struct Case {
    double flex, open, closed, closure;
  };
  const Case cases[] = {{0, 0, 70, 0},  {35, 0, 70, 0.5},  {70, 0, 70, 1}, {90, 0, 70, 1},
                        {-5, 0, 70, 0}, {20, 10, 60, 0.2}, {30, 30, 30, 0}};
  for (const Case& c : cases)
    EXPECT_NEAR(FingerFilter::closure_of(c.flex, c.open, c.closed), c.closure, 1e-12);
}

}  // namespace
}  // namespace g2u
