// Speed of the wrist estimators: per-update cost, and a whole BROAD trial (parse + estimate).
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <string>

#include "app/estimate_series.hpp"
#include "app/imu_csv.hpp"
#include "g2u/madgwick.hpp"
#include "g2u/robust_estimator.hpp"
#include "g2u/wrist_estimator.hpp"

namespace {

using namespace g2u;

/// 1024 samples of a moving hand (varied inputs so no branch is trivially predicted).
const std::array<ImuSample, 1024>& samples() {
  static const std::array<ImuSample, 1024> s = [] {
    std::array<ImuSample, 1024> a{};
    for (std::size_t i = 0; i < a.size(); ++i) {
      const double t = static_cast<double>(i) * 0.0035;
      ImuSample& x = a[i];
      x.gyr_deg_s = {120.0 * std::sin(2.0 * t), 80.0 * std::cos(3.1 * t), 40.0 * std::sin(0.7 * t)};
      x.acc_g = {0.1 * std::sin(5.0 * t), 0.05 * std::cos(4.0 * t), 0.99};
      x.mag_uT = {20.0 * std::cos(t), 20.0 * std::sin(t), -40.0};
      x.has_mag = true;
    }
    return a;
  }();
  return s;
}

template <typename F>
void run_updates(benchmark::State& st, F& f, bool mag) {
  const auto& s = samples();
  std::size_t i = 0;
  for (auto _ : st) {
    ImuSample x = s[i++ & 1023u];
    x.has_mag = mag;
    benchmark::DoNotOptimize(f.update(x, 0.0035));
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations()));
}

void BM_MadgwickUpdateImu(benchmark::State& st) {
  Madgwick f;
  run_updates(st, f, false);
}
BENCHMARK(BM_MadgwickUpdateImu);

void BM_MadgwickUpdateMarg(benchmark::State& st) {
  Madgwick f;
  run_updates(st, f, true);
}
BENCHMARK(BM_MadgwickUpdateMarg);

void BM_RobustUpdate9D(benchmark::State& st) {
  RobustEstimator f;
  run_updates(st, f, true);
}
BENCHMARK(BM_RobustUpdate9D);

void BM_RobustUpdate6D(benchmark::State& st) {
  RobustEstimator f;
  run_updates(st, f, false);
}
BENCHMARK(BM_RobustUpdate6D);

void BM_WristEstimatorRobust9D(benchmark::State& st) {
  WristEstimator f;
  run_updates(st, f, true);
}
BENCHMARK(BM_WristEstimatorRobust9D);

/// Parse one BROAD trial and run the robust estimator over it (what `g2u estimate` does, minus
/// process start and output formatting; scripts/bench-estimate times the real command).
void BM_BroadTrialParseAndEstimate(benchmark::State& st) {
  const std::string path = std::string(G2U_BROAD_DIR) + "/02_undisturbed_slow_rotation_B.imu.csv";
  if (!std::filesystem::exists(path)) {
    st.SkipWithError("BROAD trials absent (../shared/broad)");
    return;
  }
  std::string text;
  app::read_file(path, text);
  std::size_t rows = 0;
  for (auto _ : st) {
    const auto csv = app::parse_imu_csv(text, path);
    const auto q = app::estimate_series(csv.rows, 285.714, WristEstimatorParams{});
    rows = q.size();
    benchmark::DoNotOptimize(q.data());
  }
  st.counters["rows"] = static_cast<double>(rows);
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * rows));
}
BENCHMARK(BM_BroadTrialParseAndEstimate)->Unit(benchmark::kMillisecond);

}  // namespace
