// Running the wrist estimator over a recorded series (what `g2u estimate`, tests and benchmarks share).
#pragma once

#include <vector>

#include "app/imu_csv.hpp"
#include "g2u/wrist_estimator.hpp"

namespace g2u::app {

/// Time step for row i: the nominal 1/rate_hz, unless consecutive t_s differ from it by more than
/// half a period (a gap or a jump): then the measured difference (screened by the estimator).
double series_step_s(const std::vector<ImuCsvRow>& rows, std::size_t i, double rate_hz);

/// One orientation (sensor-to-earth, ENU) per row. `counters`, when given, receives the totals.
std::vector<Quat> estimate_series(const std::vector<ImuCsvRow>& rows, double rate_hz,
                                  const WristEstimatorParams& params, EstimatorCounters* counters = nullptr);

}  // namespace g2u::app
