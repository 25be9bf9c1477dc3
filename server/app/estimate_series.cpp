// Running the wrist estimator over a recorded series.
#include "app/estimate_series.hpp"

#include <cmath>

namespace g2u::app {

double series_step_s(const std::vector<ImuCsvRow>& rows, std::size_t i, double rate_hz) {
  const double nominal_s = 1.0 / rate_hz;
  if (i == 0 || i >= rows.size()) return nominal_s;
  const double d = rows[i].t_s - rows[i - 1].t_s;
  if (!std::isfinite(d)) return nominal_s;  // a broken time stamp: assume the nominal step
  // Jitter in the written time stamps is ignored; a gap or a jump is passed on (and screened).
  return std::fabs(d - nominal_s) <= 0.5 * nominal_s ? nominal_s : d;
}

std::vector<Quat> estimate_series(const std::vector<ImuCsvRow>& rows, double rate_hz,
                                  const WristEstimatorParams& params, EstimatorCounters* counters) {
  WristEstimator est(params);
  std::vector<Quat> out;
  out.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    out.push_back(est.update(rows[i].sample, series_step_s(rows, i, rate_hz)));
  if (counters != nullptr) *counters = est.counters();
  return out;
}

}  // namespace g2u::app
