// Tests of the calibration solvers on synthetic data: good data -> the known answer, bad data -> the reason.
#include "g2u/calibration_solvers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

using g2u::ImuSample;
using g2u::Quat;
using g2u::Vec3;

// ---- gyro bias ----

std::vector<ImuSample> still_window(std::size_t n, Vec3 bias, double gyro_noise, double acc_noise,
                                    unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, gyro_noise), a(0.0, acc_noise);
  std::vector<ImuSample> out(n);
  for (auto& s : out) {
    s.gyr_deg_s = bias + Vec3{g(rng), g(rng), g(rng)};
    s.acc_g = Vec3{0.02, -0.01, 0.999} + Vec3{a(rng), a(rng), a(rng)};
  }
  return out;
}

TEST(GyroBiasSolver, RecoversBiasFromStillWindow) {
  const Vec3 bias{1.25, -0.8, 0.33};
  const auto w = still_window(400, bias, 0.1, 0.003, 1);
  const auto r = g2u::solve_gyro_bias(w);
  ASSERT_TRUE(r.ok) << r.reason << ": " << r.detail;
  EXPECT_NEAR(r.value.x, bias.x, 0.02);
  EXPECT_NEAR(r.value.y, bias.y, 0.02);
  EXPECT_NEAR(r.value.z, bias.z, 0.02);
  EXPECT_NEAR(r.quality, 0.1, 0.015);  // the residual std-dev is the noise
  EXPECT_TRUE(r.reason.empty());
}

TEST(GyroBiasSolver, RefusesWithReason) {
  struct Case {
    const char* name;
    std::vector<ImuSample> window;
    const char* reason;
  };
  auto rotating = still_window(300, {0, 0, 0}, 0.1, 0.003, 2);
  for (std::size_t i = 0; i < rotating.size(); ++i)
    rotating[i].gyr_deg_s.z += 20.0 * std::sin(0.05 * static_cast<double>(i));
  auto shaken = still_window(300, {0, 0, 0}, 0.1, 0.003, 3);  // 0.2 g at 0.8 Hz (100 Hz samples)
  for (std::size_t i = 0; i < shaken.size(); ++i)
    shaken[i].acc_g.x += 0.2 * std::sin(0.05 * static_cast<double>(i));
  // A slow sway over 20 s: 1 deg/s peak (below the std-dev limit) but the hand turns 6.4 deg.
  auto swaying = still_window(2000, {0.5, 0, 0}, 0.1, 0.003, 7);
  for (std::size_t i = 0; i < swaying.size(); ++i)
    swaying[i].gyr_deg_s.z += std::sin(2.0 * g2u::kPi * 0.05 * 0.01 * static_cast<double>(i));
  auto with_nan = still_window(300, {0, 0, 0}, 0.1, 0.003, 4);
  with_nan[17].gyr_deg_s.y = std::nan("");
  const Case cases[] = {
      {"too few", still_window(50, {0, 0, 0}, 0.1, 0.003, 5), "too_few_samples"},
      {"gyro moving", rotating, "moving"},
      {"acc moving", shaken, "moving"},
      {"slow sway", swaying, "moving"},
      {"nan", with_nan, "non_finite"},
      {"huge bias", still_window(300, {45, 0, 0}, 0.1, 0.003, 6), "bias_implausible"},
  };
  for (const Case& c : cases) {
    const auto r = g2u::solve_gyro_bias(c.window);
    EXPECT_FALSE(r.ok) << c.name;
    EXPECT_EQ(r.reason, c.reason) << c.name << ": " << r.detail;
    EXPECT_FALSE(r.detail.empty()) << c.name;
  }
}

TEST(GyroBiasSolver, TremorIsNotMovement) {
  // A resting hand: physiological tremor (0.2 deg at ~9 Hz per axis, 11 deg/s peak; raw std-dev
  // ~8 deg/s) on top of the bias, and the acc wobbling with the tilt (0.2 deg: 0.0035 g). The bias
  // is the window mean whatever the tremor.
  struct Case {
    double rate_hz;
    double tremor_deg;
    double freq_hz;
  };
  const Case cases[] = {{100.0, 0.2, 9.0}, {200.0, 0.2, 8.0}, {200.0, 0.05, 11.0}, {50.0, 0.15, 10.0}};
  const Vec3 bias{-1.2, -1.4, -1.85};
  for (const Case& c : cases) {
    auto w = still_window(static_cast<std::size_t>(3.0 * c.rate_hz), bias, 0.1, 0.003, 9);
    const double om = 2.0 * g2u::kPi * c.freq_hz, amp = c.tremor_deg * om;
    for (std::size_t i = 0; i < w.size(); ++i) {
      const double t = static_cast<double>(i) / c.rate_hz;
      w[i].gyr_deg_s = w[i].gyr_deg_s + Vec3{amp * std::cos(om * t), amp * std::cos(1.07 * om * t + 1.0),
                                             amp * std::cos(0.94 * om * t + 2.0)};
      w[i].acc_g.x += c.tremor_deg * g2u::kDegToRad * std::sin(om * t);
    }
    g2u::GyroBiasParams p;
    p.sample_rate_hz = c.rate_hz;
    const auto r = g2u::solve_gyro_bias(w, p);
    ASSERT_TRUE(r.ok) << c.rate_hz << " Hz " << c.tremor_deg << " deg: " << r.reason << ": " << r.detail;
    // Incomplete tremor cycles leave at most (angle swing / window) per axis: 2 * tremor / 3 s.
    EXPECT_LT(g2u::norm(r.value - bias), std::sqrt(3.0) * 2.0 * c.tremor_deg / 3.0 + 0.02) << c.rate_hz;
    EXPECT_GT(r.quality, c.tremor_deg * om * 0.5) << c.rate_hz;  // quality reports the tremor
    // The old rule (raw per-axis std-dev <= 1 deg/s) refuses every one of these windows.
    g2u::GyroBiasParams raw = p;
    raw.tremor_cutoff_hz = 0.0;
    EXPECT_EQ(g2u::solve_gyro_bias(w, raw).reason, "moving") << c.rate_hz;
  }
}

// ---- neutral pose ----

std::vector<Quat> jittered(Quat centre, std::size_t n, double jitter_deg, unsigned seed, bool flip_signs) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, jitter_deg * g2u::kDegToRad);
  std::vector<Quat> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    Quat q = centre * g2u::from_rotation_vector({d(rng), d(rng), d(rng)});
    if (flip_signs && i % 2 == 1) q = Quat{-q.w, -q.x, -q.y, -q.z};  // same rotation
    out[i] = q;
  }
  return out;
}

TEST(NeutralPoseSolver, AveragesAndIgnoresQuaternionSign) {
  const Quat centre = g2u::from_euler({0.2, -0.3, 1.1});
  const auto w = jittered(centre, 200, 0.4, 7, true);
  const auto r = g2u::solve_neutral_pose(w);
  ASSERT_TRUE(r.ok) << r.reason << ": " << r.detail;
  EXPECT_LT(g2u::angle_of(g2u::conj(centre) * r.value) * g2u::kRadToDeg, 0.15);
  EXPECT_GT(r.quality, 0.3);  // RMS angle of the jitter: about 0.4 * sqrt(3) deg
  EXPECT_LT(r.quality, 1.0);
}

TEST(NeutralPoseSolver, RefusesWhenMovingOrShort) {
  const Quat centre = g2u::from_euler({0.0, 0.5, 0.0});
  auto moving = jittered(centre, 200, 0.3, 8, false);
  for (std::size_t i = 0; i < moving.size(); ++i) {
    moving[i] = g2u::from_axis_angle({0, 0, 1}, 0.002 * static_cast<double>(i)) * moving[i];  // 23 deg sweep
  }
  EXPECT_EQ(g2u::solve_neutral_pose(moving).reason, "moving");
  EXPECT_EQ(g2u::solve_neutral_pose(jittered(centre, 10, 0.3, 9, false)).reason, "too_few_samples");
  auto bad = jittered(centre, 100, 0.3, 10, false);
  bad[3] = Quat{std::nan(""), 0, 0, 0};
  EXPECT_EQ(g2u::solve_neutral_pose(bad).reason, "non_finite");
}

// ---- magnetometer ellipsoid ----

struct MagTruth {
  Vec3 hard{25.0, -12.0, 40.0};
  // Symmetric positive definite soft iron (what the solver returns by construction).
  std::array<double, 9> soft{1.10, 0.05, 0.02, 0.05, 0.90, -0.03, 0.02, -0.03, 1.00};
  double field = 48.0;
};

/// Raw readings: raw = soft^-1 (field * u) + hard, u uniform over the directions allowed by keep.
template <class Keep>
std::vector<Vec3> mag_samples(const MagTruth& t, std::size_t n, double noise_uT, unsigned seed, Keep keep) {
  // Invert the 3x3 soft iron (cofactors).
  const auto& m = t.soft;
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  const std::array<double, 9> inv{(m[4] * m[8] - m[5] * m[7]) / det, (m[2] * m[7] - m[1] * m[8]) / det,
                                  (m[1] * m[5] - m[2] * m[4]) / det, (m[5] * m[6] - m[3] * m[8]) / det,
                                  (m[0] * m[8] - m[2] * m[6]) / det, (m[2] * m[3] - m[0] * m[5]) / det,
                                  (m[3] * m[7] - m[4] * m[6]) / det, (m[1] * m[6] - m[0] * m[7]) / det,
                                  (m[0] * m[4] - m[1] * m[3]) / det};
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0), noise(0.0, noise_uT);
  std::vector<Vec3> out;
  while (out.size() < n) {
    const Vec3 u = g2u::normalized(Vec3{gauss(rng), gauss(rng), gauss(rng)});
    if (!keep(u)) continue;
    const Vec3 f = u * t.field;
    const Vec3 raw{inv[0] * f.x + inv[1] * f.y + inv[2] * f.z, inv[3] * f.x + inv[4] * f.y + inv[5] * f.z,
                   inv[6] * f.x + inv[7] * f.y + inv[8] * f.z};
    out.push_back(raw + t.hard + Vec3{noise(rng), noise(rng), noise(rng)});
  }
  return out;
}

TEST(MagEllipsoidSolver, RecoversKnownHardAndSoftIronWithinOnePercent) {
  const MagTruth t;
  const auto samples = mag_samples(t, 600, 0.2, 11, [](Vec3) { return true; });
  g2u::MagFitParams p;
  p.field_uT = t.field;
  const auto r = g2u::solve_mag_ellipsoid(samples, p);
  ASSERT_TRUE(r.ok) << r.reason << ": " << r.detail;
  const double hard_norm = g2u::norm(t.hard);
  EXPECT_LT(g2u::norm(r.value.hard_iron_uT - t.hard) / hard_norm, 0.01);
  double err2 = 0.0, ref2 = 0.0;
  for (std::size_t i = 0; i < 9; ++i) {
    err2 += (r.value.soft_iron[i] - t.soft[i]) * (r.value.soft_iron[i] - t.soft[i]);
    ref2 += t.soft[i] * t.soft[i];
    EXPECT_NEAR(r.value.soft_iron[i], t.soft[i], 0.01 * 1.1) << "element " << i;
  }
  EXPECT_LT(std::sqrt(err2 / ref2), 0.01);
  EXPECT_DOUBLE_EQ(r.value.field_uT, t.field);
  EXPECT_LT(r.quality, 0.5);  // about the 0.2 uT noise
  EXPECT_GT(r.value.coverage, 0.95);
}

TEST(MagEllipsoidSolver, FieldFromFitKeepsVolume) {
  const MagTruth t;
  const auto samples = mag_samples(t, 600, 0.0, 12, [](Vec3) { return true; });
  const auto r = g2u::solve_mag_ellipsoid(samples);  // field_uT = 0: estimated
  ASSERT_TRUE(r.ok) << r.reason << ": " << r.detail;
  // Without the field given, soft = true soft / cbrt(det(true soft)), field = 48 * cbrt(det) ... so
  // |soft (raw - hard)| = field still holds with the fitted values; check the product directly.
  const auto& m = t.soft;
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  const double s = std::cbrt(det);
  EXPECT_NEAR(r.value.field_uT, t.field / s, 1e-6 * t.field);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_NEAR(r.value.soft_iron[i], t.soft[i] / s, 1e-6);
  EXPECT_LT(g2u::norm(r.value.hard_iron_uT - t.hard), 1e-6);
  EXPECT_LT(r.quality, 1e-6);
}

TEST(MagEllipsoidSolver, RefusesPoorCoverageAndBadData) {
  const MagTruth t;
  // Rotation about one axis only: the readings lie on a circle.
  const auto planar = mag_samples(t, 400, 0.2, 13, [](Vec3 u) { return std::fabs(u.z) < 0.05; });
  EXPECT_EQ(g2u::solve_mag_ellipsoid(planar).reason, "insufficient_rotation");
  // A cap of directions: enough spread for the covariance but few cells visited.
  const auto cap = mag_samples(t, 400, 0.2, 14, [](Vec3 u) { return u.z > 0.6; });
  g2u::MagFitParams p;
  p.min_eigen_ratio = 0.0;  // let it through to the coverage check
  const auto rc = g2u::solve_mag_ellipsoid(cap, p);
  EXPECT_EQ(rc.reason, "insufficient_coverage") << rc.detail;
  EXPECT_EQ(g2u::solve_mag_ellipsoid(mag_samples(t, 50, 0.2, 15, [](Vec3) { return true; })).reason,
            "too_few_samples");
  auto with_inf = mag_samples(t, 300, 0.2, 16, [](Vec3) { return true; });
  with_inf[5].y = INFINITY;
  EXPECT_EQ(g2u::solve_mag_ellipsoid(with_inf).reason, "non_finite");
  // Noise of 20 % of the field: the fit is refused as poor.
  const auto noisy = mag_samples(t, 600, 10.0, 17, [](Vec3) { return true; });
  const auto rn = g2u::solve_mag_ellipsoid(noisy);
  EXPECT_FALSE(rn.ok);
  EXPECT_TRUE(rn.reason == "poor_fit" || rn.reason == "not_ellipsoid") << rn.reason;
}

// ---- finger range ----

std::vector<double> flex_window(double mean, double noise, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(mean, noise);
  std::vector<double> out(n);
  for (auto& x : out) x = d(rng);
  return out;
}

TEST(FingerRangeSolver, MeansOfBothPoses) {
  const auto r = g2u::solve_finger_range(flex_window(3.0, 0.8, 100, 20), flex_window(82.0, 1.2, 100, 21));
  ASSERT_TRUE(r.ok) << r.reason << ": " << r.detail;
  EXPECT_NEAR(r.value.flex_open_deg, 3.0, 0.3);
  EXPECT_NEAR(r.value.flex_closed_deg, 82.0, 0.4);
  EXPECT_TRUE(r.value.calibrated);
  EXPECT_NEAR(r.quality, std::sqrt(0.5 * (0.64 + 1.44)), 0.2);
}

TEST(FingerRangeSolver, RefusesWithReason) {
  struct Case {
    const char* name;
    std::vector<double> open, closed;
    const char* reason;
  };
  auto nan_open = flex_window(0.0, 1.0, 50, 22);
  nan_open[9] = std::nan("");
  const Case cases[] = {
      {"small range", flex_window(5.0, 1.0, 50, 23), flex_window(30.0, 1.0, 50, 24), "range_too_small"},
      {"inverted", flex_window(60.0, 1.0, 50, 25), flex_window(0.0, 1.0, 50, 26), "range_too_small"},
      {"noisy", flex_window(0.0, 9.0, 50, 27), flex_window(80.0, 1.0, 50, 28), "noisy"},
      {"short", flex_window(0.0, 1.0, 5, 29), flex_window(80.0, 1.0, 50, 30), "too_few_samples"},
      {"nan", nan_open, flex_window(80.0, 1.0, 50, 31), "non_finite"},
  };
  for (const Case& c : cases) {
    const auto r = g2u::solve_finger_range(c.open, c.closed);
    EXPECT_FALSE(r.ok) << c.name;
    EXPECT_EQ(r.reason, c.reason) << c.name << ": " << r.detail;
  }
}

}  // namespace
