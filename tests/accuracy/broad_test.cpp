// Orientation accuracy on the BROAD trials (Laidig et al. 2021) against optical ground truth.
//
// Scored like BROAD: rows with movement == 1 and finite truth; e = q * conj(r);
// total = 2 acos|e_w|, inclination = 2 acos sqrt(e_w^2 + e_z^2), heading = 2 atan|e_z / e_w|;
// RMSE in degrees. Nothing here is tuned to these files (other trials are held out).
// The trials are read from $G2U_BROAD_DIR, else the build's G2U_BROAD_DIR: only an absent folder
// skips (saying where it looked); a folder without every trial, or with one unreadable, fails.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iterator>
#include <string>
#include <vector>

#include "app/estimate_series.hpp"
#include "app/imu_csv.hpp"
#include "g2u/wrist_estimator.hpp"

namespace g2u {
namespace {

namespace fs = std::filesystem;

constexpr double kRateHz = 285.714;
const char* const kTrials[] = {"02_undisturbed_slow_rotation_B", "07_undisturbed_fast_rotation_B",
                               "15_undisturbed_fast_translation_A", "32_disturbed_attached_magnet_1cm"};

struct Score {
  double total_deg = 0.0;
  double inclination_deg = 0.0;
  double heading_deg = 0.0;
  std::size_t rows = 0;
};

Score score(const std::vector<Quat>& est, const std::vector<app::TruthCsvRow>& truth) {
  double st = 0.0, si = 0.0, sh = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < truth.size() && i < est.size(); ++i) {
    const app::TruthCsvRow& r = truth[i];
    if (!r.movement || !is_finite(r.q)) continue;
    const Quat e = est[i] * conj(r.q);
    const double t = 2.0 * std::acos(std::fmin(1.0, std::fabs(e.w)));
    const double c = std::sqrt(e.w * e.w + e.z * e.z);
    const double inc = 2.0 * std::acos(std::fmin(1.0, c));
    const double h = 2.0 * std::atan(std::fabs(e.z / e.w));
    st += t * t;
    si += inc * inc;
    sh += h * h;
    ++n;
  }
  if (n == 0) return {};
  const double dn = static_cast<double>(n);
  return {std::sqrt(st / dn) * kRadToDeg, std::sqrt(si / dn) * kRadToDeg, std::sqrt(sh / dn) * kRadToDeg, n};
}

struct Trial {
  std::string name;
  std::vector<app::ImuCsvRow> imu;
  std::vector<app::TruthCsvRow> truth;
};

// The BROAD folder: $G2U_BROAD_DIR when set, else the build's (G2U_SHARED_DIR/broad in CMake).
fs::path broad_dir() {
  const char* env = std::getenv("G2U_BROAD_DIR");
  return env != nullptr && *env != '\0' ? fs::path(env) : fs::path(G2U_BROAD_DIR);
}

struct Broad {
  bool present = false;  ///< the folder exists: every trial must then load
  std::string error;     ///< why a trial could not be read (the tests fail with it)
  std::vector<Trial> trials;
};

/// Loads the four trials once. Only an absent folder skips; an existing folder with a missing,
/// unreadable or malformed trial file fails every test that needs it.
const Broad& broad() {
  static const Broad loaded = [] {
    Broad b;
    const fs::path dir = broad_dir();
    b.present = fs::is_directory(dir);
    if (!b.present) return b;
    for (const char* name : kTrials) {
      auto imu = app::read_imu_csv((dir / (std::string(name) + ".imu.csv")).string());
      auto truth = app::read_truth_csv((dir / (std::string(name) + ".truth.csv")).string());
      if (!imu.ok() || !truth.ok()) {
        b.error = "BROAD trial " + std::string(name) + " in " + dir.string() + ": " + imu.error +
                  (imu.ok() || truth.ok() ? "" : "; ") + truth.error;
        b.trials.clear();
        return b;
      }
      b.trials.push_back({name, std::move(imu.rows), std::move(truth.rows)});
    }
    return b;
  }();
  return loaded;
}

const std::vector<Trial>& trials() { return broad().trials; }

#define REQUIRE_BROAD()                                                                          \
  do {                                                                                           \
    if (!broad().present)                                                                        \
      GTEST_SKIP() << "BROAD data absent at " << broad_dir().string() << " (set G2U_BROAD_DIR)"; \
    ASSERT_EQ(broad().error, "");                                                                \
    ASSERT_EQ(trials().size(), std::size(kTrials));                                              \
  } while (false)

std::vector<Score> run_all(const WristEstimatorParams& p, const char* label) {
  std::vector<Score> out;
  Score avg;
  std::printf("%-34s %-28s %7s %7s %7s\n", label, "trial", "total", "incl", "heading");
  for (const Trial& t : trials()) {
    EstimatorCounters c;
    const Score s = score(app::estimate_series(t.imu, kRateHz, p, &c), t.truth);
    EXPECT_GT(s.rows, 10000u) << t.name;
    EXPECT_EQ(c.nonfinite + c.bad_dt + c.numeric_resets, 0u) << t.name;
    std::printf("%-34s %-28s %7.2f %7.2f %7.2f\n", "", t.name.c_str(), s.total_deg, s.inclination_deg,
                s.heading_deg);
    avg.total_deg += s.total_deg / 4.0;
    avg.inclination_deg += s.inclination_deg / 4.0;
    avg.heading_deg += s.heading_deg / 4.0;
    out.push_back(s);
  }
  std::printf("%-34s %-28s %7.2f %7.2f %7.2f\n", "", "average", avg.total_deg, avg.inclination_deg,
              avg.heading_deg);
  out.push_back(avg);
  return out;
}

WristEstimatorParams madgwick(double beta, bool mag, bool legacy) {
  WristEstimatorParams p;
  p.kind = WristFilterKind::madgwick;
  p.use_mag = mag;
  p.madgwick.beta = beta;
  p.madgwick.legacy_half_field = legacy;
  return p;
}

TEST(BroadAccuracy, RobustBeatsTheTargets) {
  REQUIRE_BROAD();
  WristEstimatorParams p;  // defaults: robust, magnetometer on
  const std::vector<Score> s = run_all(p, "robust 9D (defaults)");
  // Targets: VQF 9D averages 3.28 / 0.62 here (its heading fails in trial 32); we must notice the
  // unusable magnetometer there: total <= 2.5 deg and inclination <= 0.8 deg on average.
  EXPECT_LE(s[4].total_deg, 2.5);
  EXPECT_LE(s[4].inclination_deg, 0.8);
  for (int i = 0; i < 4; ++i) EXPECT_LE(s[i].total_deg, 4.0) << kTrials[i];  // no trial falls apart
}

TEST(BroadAccuracy, RobustHoldsAtGloveRates) {
  REQUIRE_BROAD();
  // The parameters are time constants, not per-sample gains: at a third and a sixth of the rate
  // (95 and 48 Hz, like the glove) the figures must stay close. Decimation averages the gyro over
  // the dropped samples (what a sensor's own low-pass does) and keeps the last acc and mag.
  for (int n : {3, 6}) {
    Score avg;
    for (const Trial& t : trials()) {
      std::vector<app::ImuCsvRow> imu;
      std::vector<app::TruthCsvRow> truth;
      for (std::size_t i = static_cast<std::size_t>(n) - 1; i < t.imu.size();
           i += static_cast<std::size_t>(n)) {
        app::ImuCsvRow r = t.imu[i];
        Vec3 g{};
        for (std::size_t k = i + 1 - static_cast<std::size_t>(n); k <= i; ++k)
          g = g + t.imu[k].sample.gyr_deg_s;
        r.sample.gyr_deg_s = g / n;
        imu.push_back(r);
        truth.push_back(t.truth[i]);
      }
      const Score s = score(app::estimate_series(imu, kRateHz / n, WristEstimatorParams{}), truth);
      std::printf("robust 9D at %6.2f Hz %-34s %7.2f %7.2f\n", kRateHz / n, t.name.c_str(), s.total_deg,
                  s.inclination_deg);
      avg.total_deg += s.total_deg / 4.0;
      avg.inclination_deg += s.inclination_deg / 4.0;
    }
    std::printf("robust 9D at %6.2f Hz %-34s %7.2f %7.2f\n", kRateHz / n, "average", avg.total_deg,
                avg.inclination_deg);
    EXPECT_LE(avg.total_deg, 2.5) << n;
    EXPECT_LE(avg.inclination_deg, 0.8) << n;
  }
}

TEST(BroadAccuracy, RobustSixAxisInclination) {
  REQUIRE_BROAD();
  WristEstimatorParams p;
  p.use_mag = false;
  const std::vector<Score> s = run_all(p, "robust 6D (inclination counts)");
  // The magnetometer never changes the inclination path: the same as 9D, VQF 6D averages 0.62.
  EXPECT_LE(s[4].inclination_deg, 0.8);
}

TEST(BroadAccuracy, MadgwickWithTheAhrsSlipReproducesTheReadme) {
  REQUIRE_BROAD();
  // The README's Madgwick figures come from npm ahrs (MARG slip b/2, NWU, converted to ENU).
  // Reproducing them to rounding shows that frames, conversion and scoring line up.
  const double readme_total[] = {1.50, 5.00, 12.30, 15.76};
  const double readme_incl[] = {0.80, 2.50, 4.62, 4.97};
  const std::vector<Score> s = run_all(madgwick(0.12, true, true), "madgwick 0.12 9D, ahrs slip");
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(s[i].total_deg, readme_total[i], 0.02) << kTrials[i];
    EXPECT_NEAR(s[i].inclination_deg, readme_incl[i], 0.02) << kTrials[i];
  }
}

TEST(BroadAccuracy, MadgwickCorrectedMathsLandsNearTheReadme) {
  REQUIRE_BROAD();
  // Corrected report maths weights the magnetometer twice as much as ahrs does (b, not b/2):
  // heading improves where the field is clean and fast motion tilts more where mag and gravity
  // gradients compete; trial 32's magnet spoils both. Measured and explained in docs/estimators.md;
  // "near" = the 4-trial average within 15 % of ahrs' (8.64 / 3.22) and no trial off by > 40 %.
  const double readme_total[] = {1.50, 5.00, 12.30, 15.76};
  const std::vector<Score> s = run_all(madgwick(0.12, true, false), "madgwick 0.12 9D, corrected");
  EXPECT_NEAR(s[4].total_deg, 8.64, 0.15 * 8.64);
  EXPECT_NEAR(s[4].inclination_deg, 3.22, 0.15 * 3.22 + 0.2);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(s[i].total_deg, readme_total[i], 0.4 * readme_total[i]) << kTrials[i];
  // And the robust estimator is far better than either.
  WristEstimatorParams r;
  EXPECT_LT(run_all(r, "robust 9D (for comparison)")[4].total_deg, 0.5 * s[4].total_deg);
}

// Without the magnetometer the heading is unobservable: 6D Madgwick keeps the heading it started
// with (the trial's initial heading offset against the optical frame) plus gyro drift, so its
// heading error is tens of degrees (measured 77 / 74 / 136 / 85 deg), many times the 9D filter's
// (1.4 / 3.9 / 7.4 / 15.0), while its inclination stays close to the 9D figures (measured 0.93 /
// 2.25 / 5.83 / 3.62 deg; better than 9D's 6.59 in trial 32, whose magnet drags 9D's inclination
// too). Bounds: heading above 50 deg and 3 x the 9D heading, below 150 deg; inclination below
// the measured value + ~25 %. 6D Madgwick is identical to npm ahrs (the crosscheck).
TEST(BroadAccuracy, MadgwickSixAxis) {
  REQUIRE_BROAD();
  const std::vector<Score> nine = run_all(madgwick(0.12, true, false), "madgwick 0.12 9D, corrected");
  const std::vector<Score> six = run_all(madgwick(0.12, false, false), "madgwick 0.12 6D");
  const double inclination_ceiling_deg[] = {1.2, 2.8, 7.0, 4.5};
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(six[i].heading_deg, 50.0) << kTrials[i];
    EXPECT_GT(six[i].heading_deg, 3.0 * nine[i].heading_deg) << kTrials[i];
    EXPECT_LT(six[i].heading_deg, 150.0) << kTrials[i];
    EXPECT_LT(six[i].inclination_deg, inclination_ceiling_deg[i]) << kTrials[i];
  }
}

}  // namespace
}  // namespace g2u
